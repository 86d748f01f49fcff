-- bearingdx schema 7: the position of an outer-race pit as an axis of the database. An outer
-- pit away from the load centre carries less load and strikes softer, so that a pit at 3:00
-- looks like a smaller one at 6:00; a build may now simulate outer pits at several positions
-- (BuildSpec::outer_angles_deg), each row recording its own. Degrees from the load centre
-- (0 = 6:00 under gravity, 90 = 3:00, 180 = 12:00); 0 for inner, ball and healthy rows and for
-- every row built before schema 7 (their outer pits were all at the load centre).
ALTER TABLE rows ADD COLUMN defect_angle_deg REAL NOT NULL DEFAULT 0;
