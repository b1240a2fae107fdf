-- Version 2 -> 3: run ids are never given out again (AUTOINCREMENT), each
-- run has a uuid and the build it ran on, and a run that ended by an error
-- has the status 'error'.
-- SQLite cannot change a table's constraints in place: runs is rebuilt
-- (the program runs this with foreign keys off, so the rows of run_params,
-- run_state, samples and metrics stay and point to the same ids).
DROP VIEW run_summary;
CREATE TABLE runs_v3 (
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
    status        TEXT NOT NULL CHECK (status IN ('complete', 'interrupted', 'diverged', 'error', 'running')),
    message       TEXT,
    wall_time     REAL,
    version       TEXT NOT NULL,
    build         TEXT,
    started_at    TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
    finished_at   TEXT
);
INSERT INTO runs_v3 (id, case_name, vehicle_name, stepper, aero, dt, t_end, steps, store_every,
                     status, message, wall_time, version, started_at, finished_at)
    SELECT id, case_name, vehicle_name, stepper, aero, dt, t_end, steps, store_every,
           status, message, wall_time, version, started_at, finished_at FROM runs;
DROP TABLE runs;
ALTER TABLE runs_v3 RENAME TO runs;
CREATE VIEW run_summary AS
SELECT r.id, r.case_name, r.vehicle_name, r.stepper, r.aero, r.dt, r.t_end, r.steps,
       r.status, r.wall_time, r.started_at,
       (SELECT count(*) FROM samples s WHERE s.run = r.id) AS samples,
       (SELECT value FROM metrics m WHERE m.run = r.id AND m.name = 'final_vT') AS final_vT,
       (SELECT value FROM metrics m WHERE m.run = r.id AND m.name = 'final_gamma') AS final_gamma
FROM runs r;
-- Version 2 wrote 0 for the vortex-lattice outputs of a run of another
-- model; that model did not fly: they are NULL, as version 3 writes them.
UPDATE samples SET CLw = NULL, CDw = NULL, CMw = NULL, wake = NULL, heave = NULL, wpitch = NULL,
                   GammaTE = NULL
    WHERE run IN (SELECT id FROM runs WHERE aero <> 'uvlm');
UPDATE metrics SET value = NULL
    WHERE name IN ('final_CLw', 'final_CDw', 'final_CMw', 'final_wake', 'final_heave', 'final_wpitch',
                   'final_GammaTE')
      AND run IN (SELECT id FROM runs WHERE aero <> 'uvlm');
