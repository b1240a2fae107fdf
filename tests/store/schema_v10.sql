-- The schema of version 10 (dymoflaps 0.1 before uvlm.wake_precision),
-- kept to test the migration to version 11.
-- dymoflaps database schema, version 10 (PRAGMA user_version = 10): what a new
-- database gets.  An older one is brought here by src/store/migrate_*.sql.
-- Written for people who query it with sqlite3: parameters are rows with a
-- value and a unit, the view samples has one REAL column per variable.
-- Units: SI, angles in degrees, rates in deg/s (as `help variables` says).

CREATE TABLE vehicles (
    id        INTEGER PRIMARY KEY,
    name      TEXT NOT NULL UNIQUE,
    saved_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now'))
);

CREATE TABLE cases (
    id        INTEGER PRIMARY KEY,
    name      TEXT NOT NULL UNIQUE,
    saved_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now'))
);

-- One row per parameter of a saved vehicle or case.  `value` is in `unit`
-- (degrees for angles); `text` holds choices (aero, stepper) and 'auto';
-- `si` is the exact stored value (radians for angles) that loads back
-- bit for bit.
CREATE TABLE vehicle_params (
    vehicle   INTEGER NOT NULL REFERENCES vehicles(id) ON DELETE CASCADE,
    name      TEXT NOT NULL,
    value     REAL,
    unit      TEXT NOT NULL,
    text      TEXT,
    si        REAL,
    PRIMARY KEY (vehicle, name)
);

CREATE TABLE case_params (
    "case"    INTEGER NOT NULL REFERENCES cases(id) ON DELETE CASCADE,
    name      TEXT NOT NULL,
    value     REAL,
    unit      TEXT NOT NULL,
    text      TEXT,
    si        REAL,
    PRIMARY KEY ("case", name)
);

-- Ids are never given out again (AUTOINCREMENT); uuid names a run across files.
CREATE TABLE runs (
    id            INTEGER PRIMARY KEY AUTOINCREMENT,
    uuid          TEXT NOT NULL UNIQUE DEFAULT (lower(hex(randomblob(16)))),
    case_name     TEXT NOT NULL,
    vehicle_name  TEXT NOT NULL,
    stepper       TEXT NOT NULL,
    aero          TEXT NOT NULL,
    dt            REAL NOT NULL,      -- s
    t_end         REAL,               -- s, time of the last step
    steps         INTEGER,
    store_every   INTEGER NOT NULL,   -- every N-th step is in samples (and the last); 0: store_dt rules
    store_dt      REAL,               -- s between samples (store.dt, or what auto chose); NULL: store_every rules
    -- stopped: its `run until` condition held; ground: z went below 0 (stop.ground)
    status        TEXT NOT NULL CHECK (status IN ('complete', 'interrupted', 'diverged', 'error', 'running',
                                                  'stopped', 'ground')),
    message       TEXT,               -- why it stopped, when it did not complete
    stop_condition TEXT,              -- the condition of its last `run until`, as given (NULL: none)
    wall_time     REAL,               -- s
    version       TEXT NOT NULL,      -- dymoflaps version
    build         TEXT,               -- compiler, vortex-lattice kernel ISA, host: bit-identical reruns need the same
    started_at    TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
    finished_at   TEXT,
    -- The process that writes the run: a 'running' run whose process is
    -- gone (another boot, no such pid, or a pid reused: another start time)
    -- is marked 'interrupted' when this host opens the file.
    writer_pid    INTEGER,
    writer_host   TEXT,
    writer_boot   TEXT,               -- /proc/sys/kernel/random/boot_id
    writer_start  INTEGER             -- its start time, clock ticks after boot (/proc/PID/stat)
);

-- The full parameter snapshot a run started from (scope: vehicle, case, session).
CREATE TABLE run_params (
    run       INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
    scope     TEXT NOT NULL,
    name      TEXT NOT NULL,
    value     REAL,
    unit      TEXT NOT NULL,
    text      TEXT,
    si        REAL,
    PRIMARY KEY (run, scope, name)
);

-- The exact final state (SI units, radians) so `load run` can continue it.
CREATE TABLE run_state (
    run       INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
    i         INTEGER NOT NULL,   -- index in U = [x y z uI vI wI p q r Q1 Q2 Q3 Q4]
    value     REAL NOT NULL,
    PRIMARY KEY (run, i)
);

-- One row per recorded step: what the variables derive from, the state
-- (p q r in deg/s) and the loads, and one column per output of an aero
-- model (the program adds a model's columns when it opens the file).  The
-- view samples (src/store/sample_values.sql) adds the derived variables.
CREATE TABLE sample_state (
    run INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
    step INTEGER NOT NULL,
    t REAL, x REAL, y REAL, z REAL, uI REAL, vI REAL, wI REAL, p REAL, q REAL, r REAL,
    q1 REAL, q2 REAL, q3 REAL, q4 REAL, FxI REAL, FyI REAL, FzI REAL, L REAL, M REAL, N REAL,
    wxI REAL DEFAULT 0, wyI REAL DEFAULT 0, wzI REAL DEFAULT 0, -- the wind at the CG, m/s
    -- the air at the CG: kg/m^3, K, Pa, m/s (NULL in runs of versions before 6)
    rho REAL, Tair REAL, pair REAL, a REAL,
    PRIMARY KEY (run, step)
) WITHOUT ROWID;

-- Derived figures of a run (final values, periods, ...).
CREATE TABLE metrics (
    run       INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
    name      TEXT NOT NULL,
    value     REAL,
    unit      TEXT NOT NULL,
    PRIMARY KEY (run, name)
);

CREATE VIEW run_summary AS
SELECT r.id, r.case_name, r.vehicle_name, r.stepper, r.aero, r.dt, r.t_end, r.steps,
       r.status, r.wall_time, r.started_at,
       (SELECT count(*) FROM sample_state s WHERE s.run = r.id) AS samples,
       (SELECT value FROM metrics m WHERE m.run = r.id AND m.name = 'final_vT') AS final_vT,
       (SELECT value FROM metrics m WHERE m.run = r.id AND m.name = 'final_gamma') AS final_gamma
FROM runs r;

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
    start         TEXT NOT NULL DEFAULT 'initial' CHECK (start IN ('initial', 'trim')),
                                      -- each point runs from the case's init.* or from its trim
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
-- were refused) and how it ended.  'killed': its worker process died;
-- 'stopped', 'ground': its run's status (it stopped on a condition, at the ground).
CREATE TABLE sweep_points (
    sweep     INTEGER NOT NULL REFERENCES sweeps(id) ON DELETE CASCADE,
    point     INTEGER NOT NULL,   -- 1 .. points, the first parameter varying slowest
    run       INTEGER REFERENCES runs(id) ON DELETE SET NULL,
    status    TEXT NOT NULL CHECK (status IN ('pending', 'running', 'complete', 'interrupted',
                                              'diverged', 'error', 'killed', 'stopped', 'ground')),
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

-- One `modes trim`: the vehicle and case it trimmed (their parameters in
-- mode_set_params), the trim, and how the modes were found: 'jacobian'
-- (a memoryless aero model), 'identified' (aero uvlm, steady: runs
-- perturbation runs of window s, fit_residual the identified model's
-- misfit as a fraction) or 'floquet' (a flapping wing: period T s, runs
-- perturbed periods).  vT m/s, alpha, gamma, theta deg (a periodic trim:
-- at the cycle start).
CREATE TABLE mode_sets (
    id            INTEGER PRIMARY KEY AUTOINCREMENT,
    vehicle_name  TEXT NOT NULL,
    case_name     TEXT NOT NULL,
    aero          TEXT NOT NULL,
    method        TEXT NOT NULL CHECK (method IN ('jacobian', 'identified', 'floquet')),
    vT            REAL,
    alpha         REAL,
    gamma         REAL,
    theta         REAL,
    period        REAL,
    runs          INTEGER,
    window        REAL,
    fit_residual  REAL,
    computed_at   TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
    version       TEXT NOT NULL
);

-- The parameters (vehicle, case, session) the modes were found for, as in run_params.
CREATE TABLE mode_set_params (
    mode_set  INTEGER NOT NULL REFERENCES mode_sets(id) ON DELETE CASCADE,
    scope     TEXT NOT NULL,
    name      TEXT NOT NULL,
    value     REAL,
    unit      TEXT NOT NULL,
    text      TEXT,
    si        REAL,
    PRIMARY KEY (mode_set, scope, name)
);

-- One row per mode, as `modes trim` prints it: the eigenvalue (for
-- 'floquet' the exponent ln(mu)/T) re 1/s, im rad/s, zeta, wn rad/s,
-- period s (NULL: a real root), t_half s (to half, or when re > 0 to
-- double, the amplitude); mu_re, mu_im the Floquet multiplier (NULL
-- otherwise, and for an unresolved-N mode).
CREATE TABLE modes (
    mode_set  INTEGER NOT NULL REFERENCES mode_sets(id) ON DELETE CASCADE,
    k         INTEGER NOT NULL,   -- its place in the list, from 1
    name      TEXT NOT NULL,
    re        REAL NOT NULL,
    im        REAL NOT NULL,
    zeta      REAL,
    wn        REAL,
    period    REAL,
    t_half    REAL,
    mu_re     REAL,
    mu_im     REAL,
    PRIMARY KEY (mode_set, name)
);

-- Each mode's eigenvector, one row per state of the full model (body
-- axes, SI, rad: uB vB wB m/s, p q r rad/s, phi theta psi rad; x y z
-- are not identified and have no row), complex: re, im.
CREATE TABLE mode_vectors (
    mode_set  INTEGER NOT NULL,
    name      TEXT NOT NULL,
    state     TEXT NOT NULL,
    re        REAL NOT NULL,
    im        REAL NOT NULL,
    PRIMARY KEY (mode_set, name, state),
    FOREIGN KEY (mode_set, name) REFERENCES modes(mode_set, name) ON DELETE CASCADE
);
