-- Version 8 -> 9: a sweep point whose run stopped at the ground
-- (stop.ground) or on a condition has its run's status, 'ground' or
-- 'stopped', not 'complete'.  SQLite cannot change a CHECK in place:
-- sweep_points is rebuilt (foreign keys off, as in migrate_6_7.sql) and
-- the view that reads it made again.
DROP VIEW sweep_table;
CREATE TABLE sweep_points_v9 (
    sweep     INTEGER NOT NULL REFERENCES sweeps(id) ON DELETE CASCADE,
    point     INTEGER NOT NULL,
    run       INTEGER REFERENCES runs(id) ON DELETE SET NULL,
    status    TEXT NOT NULL CHECK (status IN ('pending', 'running', 'complete', 'interrupted',
                                              'diverged', 'error', 'killed', 'stopped', 'ground')),
    message   TEXT,
    PRIMARY KEY (sweep, point)
);
INSERT INTO sweep_points_v9 (sweep, point, run, status, message)
    SELECT sweep, point, run, status, message FROM sweep_points;
DROP TABLE sweep_points;
ALTER TABLE sweep_points_v9 RENAME TO sweep_points;
-- The points stored as 'complete' whose runs stopped say so now, with the
-- run's message.
UPDATE sweep_points SET (status, message) = (SELECT r.status, r.message FROM runs r WHERE r.id = sweep_points.run)
    WHERE status = 'complete' AND run IN (SELECT id FROM runs WHERE status IN ('stopped', 'ground'));
CREATE VIEW sweep_table AS
SELECT p.sweep, p.point, v.name, v.text, v.value, v.unit, p.status, p.run,
       (SELECT value FROM metrics m WHERE m.run = p.run AND m.name = 'final_gamma') AS final_gamma
FROM sweep_points p JOIN sweep_values v ON v.sweep = p.sweep AND v.point = p.point;
