-- Version 3 -> 4: samples keeps only what the variables derive from (the
-- table sample_state: the state, the loads, the models' outputs) and is a
-- view that derives the rest; each run records its store_dt and the
-- process that writes it.
-- The program then moves the rows of samples_v3 to sample_state, adding a
-- column for every output of a model the old table has, and drops it
-- (src/store/store.c, move_v3_samples; foreign keys are off meanwhile).
ALTER TABLE runs ADD COLUMN store_dt REAL;
ALTER TABLE runs ADD COLUMN writer_pid INTEGER;
ALTER TABLE runs ADD COLUMN writer_host TEXT;
ALTER TABLE runs ADD COLUMN writer_boot TEXT;
ALTER TABLE runs ADD COLUMN writer_start INTEGER;
DROP VIEW run_summary;
ALTER TABLE samples RENAME TO samples_v3;
CREATE TABLE sample_state (
    run INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
    step INTEGER NOT NULL,
    t REAL, x REAL, y REAL, z REAL, uI REAL, vI REAL, wI REAL, p REAL, q REAL, r REAL,
    q1 REAL, q2 REAL, q3 REAL, q4 REAL, FxI REAL, FyI REAL, FzI REAL, L REAL, M REAL, N REAL,
    PRIMARY KEY (run, step)
) WITHOUT ROWID;
CREATE VIEW run_summary AS
SELECT r.id, r.case_name, r.vehicle_name, r.stepper, r.aero, r.dt, r.t_end, r.steps,
       r.status, r.wall_time, r.started_at,
       (SELECT count(*) FROM sample_state s WHERE s.run = r.id) AS samples,
       (SELECT value FROM metrics m WHERE m.run = r.id AND m.name = 'final_vT') AS final_vT,
       (SELECT value FROM metrics m WHERE m.run = r.id AND m.name = 'final_gamma') AS final_gamma
FROM runs r;
