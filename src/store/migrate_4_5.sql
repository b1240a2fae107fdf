-- Version 4 -> 5: parameter sweeps (the tables sweeps, sweep_base,
-- sweep_points, sweep_values and the view sweep_table; see schema.sql).

-- A parameter sweep (`sweep`): every combination of the swept parameters'
-- values is one point, a run of the vehicle and case the sweep started
-- from with those values set.  uuid names a sweep across files (`db merge`).
CREATE TABLE sweeps (
    id            INTEGER PRIMARY KEY AUTOINCREMENT,
    uuid          TEXT NOT NULL UNIQUE DEFAULT (lower(hex(randomblob(16)))),
    name          TEXT,
    command       TEXT NOT NULL,      -- the sweep command as given
    vehicle_name  TEXT NOT NULL,
    case_name     TEXT NOT NULL,
    run_time      REAL,               -- s each point runs; NULL: the case's tend
    points        INTEGER NOT NULL,
    status        TEXT NOT NULL CHECK (status IN ('running', 'complete', 'interrupted')),
    started_at    TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
    finished_at   TEXT,
    slurm_dir     TEXT,               -- `sweep ... slurm DIR`: its job scripts and part files
    slurm_jobs    TEXT,               -- the Slurm job ids of its array and merge jobs, when submitted
    -- The process that runs its workers (as in runs; NULL for a sweep on
    -- Slurm): a 'running' sweep whose process is gone reads as interrupted.
    writer_pid    INTEGER,
    writer_host   TEXT,
    writer_boot   TEXT,
    writer_start  INTEGER
);

-- The parameters (vehicle, case, session) every point starts from, as in run_params.
CREATE TABLE sweep_base (
    sweep     INTEGER NOT NULL REFERENCES sweeps(id) ON DELETE CASCADE,
    scope     TEXT NOT NULL,
    name      TEXT NOT NULL,
    value     REAL,
    unit      TEXT NOT NULL,
    text      TEXT,
    si        REAL,
    PRIMARY KEY (sweep, scope, name)
);

-- One row per point: its run (NULL until it has one, or when its values
-- were refused) and how it ended.  'killed': its worker process died.
CREATE TABLE sweep_points (
    sweep     INTEGER NOT NULL REFERENCES sweeps(id) ON DELETE CASCADE,
    point     INTEGER NOT NULL,   -- 1 .. points, the first parameter varying slowest
    run       INTEGER REFERENCES runs(id) ON DELETE SET NULL,
    status    TEXT NOT NULL CHECK (status IN ('pending', 'running', 'complete', 'interrupted',
                                              'diverged', 'error', 'killed')),
    message   TEXT,               -- why it did not complete
    PRIMARY KEY (sweep, point)
);

-- The swept values of each point, one row per parameter: `text` as given
-- (with its unit, or a choice's name), `value` in the parameter's unit
-- (NULL for a choice).
CREATE TABLE sweep_values (
    sweep     INTEGER NOT NULL REFERENCES sweeps(id) ON DELETE CASCADE,
    point     INTEGER NOT NULL,
    k         INTEGER NOT NULL,   -- the parameter's place in the command, from 1
    name      TEXT NOT NULL,
    text      TEXT NOT NULL,
    value     REAL,
    unit      TEXT NOT NULL,
    PRIMARY KEY (sweep, point, name)
);

-- One row per point and swept parameter, with the point's status, run and final flight-path angle.
CREATE VIEW sweep_table AS
SELECT p.sweep, p.point, v.name, v.text, v.value, v.unit, p.status, p.run,
       (SELECT value FROM metrics m WHERE m.run = p.run AND m.name = 'final_gamma') AS final_gamma
FROM sweep_points p JOIN sweep_values v ON v.sweep = p.sweep AND v.point = p.point;
