-- Version 6 -> 7: the atmosphere and stop conditions.  A run may end with
-- the status 'stopped' (its `run until` condition held: stop_condition)
-- or 'ground' (stop.ground: z went below 0); sample_state records the air
-- at the CG (rho, Tair, pair, a; NULL in the rows of older runs, which did
-- not record it: their coefficients use the vehicle's rho, as before;
-- added by the program, below).
-- SQLite cannot change a CHECK in place: runs is rebuilt as in
-- migrate_2_3.sql (foreign keys off, the same ids), keeping its
-- AUTOINCREMENT counter so that the id of a deleted run is not given again.
DROP VIEW run_summary;
CREATE TABLE runs_v7 (
    id            INTEGER PRIMARY KEY AUTOINCREMENT,
    uuid          TEXT NOT NULL UNIQUE DEFAULT (lower(hex(randomblob(16)))),
    case_name     TEXT NOT NULL,
    vehicle_name  TEXT NOT NULL,
    stepper       TEXT NOT NULL,
    aero          TEXT NOT NULL,
    dt            REAL NOT NULL,
    t_end         REAL,
    steps         INTEGER,
    store_every   INTEGER NOT NULL,
    store_dt      REAL,
    status        TEXT NOT NULL CHECK (status IN ('complete', 'interrupted', 'diverged', 'error', 'running',
                                                  'stopped', 'ground')),
    message       TEXT,
    stop_condition TEXT,
    wall_time     REAL,
    version       TEXT NOT NULL,
    build         TEXT,
    started_at    TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
    finished_at   TEXT,
    writer_pid    INTEGER,
    writer_host   TEXT,
    writer_boot   TEXT,
    writer_start  INTEGER
);
INSERT INTO runs_v7 (id, uuid, case_name, vehicle_name, stepper, aero, dt, t_end, steps, store_every,
                     store_dt, status, message, wall_time, version, build, started_at, finished_at,
                     writer_pid, writer_host, writer_boot, writer_start)
    SELECT id, uuid, case_name, vehicle_name, stepper, aero, dt, t_end, steps, store_every,
           store_dt, status, message, wall_time, version, build, started_at, finished_at,
           writer_pid, writer_host, writer_boot, writer_start FROM runs;
DELETE FROM sqlite_sequence WHERE name = 'runs_v7';
INSERT INTO sqlite_sequence (name, seq) SELECT 'runs_v7', seq FROM sqlite_sequence WHERE name = 'runs';
DROP TABLE runs;
ALTER TABLE runs_v7 RENAME TO runs;
CREATE VIEW run_summary AS
SELECT r.id, r.case_name, r.vehicle_name, r.stepper, r.aero, r.dt, r.t_end, r.steps,
       r.status, r.wall_time, r.started_at,
       (SELECT count(*) FROM sample_state s WHERE s.run = r.id) AS samples,
       (SELECT value FROM metrics m WHERE m.run = r.id AND m.name = 'final_vT') AS final_vT,
       (SELECT value FROM metrics m WHERE m.run = r.id AND m.name = 'final_gamma') AS final_gamma
FROM runs r;
-- (sample_state's columns rho, Tair, pair and a: the program adds them when
-- it opens a file that lacks them, NULL in the older rows; src/store/store.c,
-- view_reads.)
-- Runs and sweeps stored before stop.ground flew through z = 0: their
-- snapshots say so, so that `rerun` and `sweep resume` fly them as they were.
INSERT OR IGNORE INTO run_params (run, scope, name, unit, text) SELECT id, 'case', 'stop.ground', '', 'off' FROM runs;
INSERT OR IGNORE INTO sweep_base (sweep, scope, name, unit, text) SELECT id, 'case', 'stop.ground', '', 'off' FROM sweeps;
