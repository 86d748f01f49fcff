-- Placeholder for the lead's 0005_bearing_catalog.sql (issue 14 items 1-3) so that the asset
-- branch's 0006 is in sequence; deleted when the branch is rebased onto main.
SELECT 1;
