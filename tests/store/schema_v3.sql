-- The schema of version 3 (dymoflaps 0.1 after migration 2 -> 3), kept to
-- test the migration to version 4.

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
    store_every   INTEGER NOT NULL,   -- every N-th step is in samples (and the last)
    status        TEXT NOT NULL CHECK (status IN ('complete', 'interrupted', 'diverged', 'error', 'running')),
    message       TEXT,               -- why it stopped, when it did not complete
    wall_time     REAL,               -- s
    version       TEXT NOT NULL,      -- dymoflaps version
    build         TEXT,               -- compiler, vortex-lattice kernel ISA, host: bit-identical reruns need the same
    started_at    TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
    finished_at   TEXT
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

-- One row per recorded step; one column per variable (see dymoflaps(1), VARIABLES).
CREATE TABLE samples (
    run INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
    step INTEGER NOT NULL,
    t REAL, x REAL, y REAL, z REAL, uI REAL, vI REAL, wI REAL,
    uB REAL, vB REAL, wB REAL, p REAL, q REAL, r REAL,
    q1 REAL, q2 REAL, q3 REAL, q4 REAL, phi REAL, theta REAL, psi REAL,
    alpha REAL, gamma REAL, vT REAL,
    FxI REAL, FyI REAL, FzI REAL, FxB REAL, FyB REAL, FzB REAL, L REAL, M REAL, N REAL,
    CL REAL, CD REAL, CM REAL, CXI REAL, CZI REAL, CXB REAL, CZB REAL, LD REAL,
    CLw REAL, CDw REAL, CMw REAL, wake REAL, heave REAL, wpitch REAL, GammaTE REAL,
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
       (SELECT count(*) FROM samples s WHERE s.run = r.id) AS samples,
       (SELECT value FROM metrics m WHERE m.run = r.id AND m.name = 'final_vT') AS final_vT,
       (SELECT value FROM metrics m WHERE m.run = r.id AND m.name = 'final_gamma') AS final_gamma
FROM runs r;
