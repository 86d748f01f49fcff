-- bearingdx schema 5: bearings are data. The bearings table becomes the catalog that every
-- command and RPC resolves a designation against: seeded here with the built-in entries
-- (the same numbers as engine/core/bearing.cc, checked by store_test), extended by
-- `diagctl bearing add`. A stored geometry is never changed, so a build's bearing row is the
-- geometry it was made with.
ALTER TABLE bearings ADD COLUMN origin TEXT NOT NULL DEFAULT 'user'
  CHECK (origin IN ('builtin', 'user'));
-- 1 when bore, outside diameter and width were not given and come from
-- EstimateRingDimensions (engine/core/bearing.h).
ALTER TABLE bearings ADD COLUMN ring_dimensions_estimated INTEGER NOT NULL DEFAULT 0
  CHECK (ring_dimensions_estimated IN (0, 1));
ALTER TABLE bearings ADD COLUMN added_utc TEXT NOT NULL DEFAULT '';

INSERT OR IGNORE INTO bearings (designation, num_balls, ball_diameter_mm, pitch_diameter_mm,
                                contact_angle_rad, bore_mm, outside_diameter_mm, width_mm)
VALUES ('6205-2RS', 9, 7.94, 39.04, 0.0, 25.0, 52.0, 15.0),
       ('6203-2RS', 8, 6.75, 28.50, 0.0, 17.0, 40.0, 12.0);
UPDATE bearings SET origin = 'builtin'
 WHERE (designation = '6205-2RS' AND num_balls = 9 AND ball_diameter_mm = 7.94
        AND pitch_diameter_mm = 39.04 AND contact_angle_rad = 0.0 AND bore_mm = 25.0
        AND outside_diameter_mm = 52.0 AND width_mm = 15.0)
    OR (designation = '6203-2RS' AND num_balls = 8 AND ball_diameter_mm = 6.75
        AND pitch_diameter_mm = 28.50 AND contact_angle_rad = 0.0 AND bore_mm = 17.0
        AND outside_diameter_mm = 40.0 AND width_mm = 12.0);
