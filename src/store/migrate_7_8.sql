-- Version 7 -> 8: the modes of trimmed flights (`modes trim`): the tables
-- mode_sets, mode_set_params, modes and mode_vectors (see schema.sql).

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
