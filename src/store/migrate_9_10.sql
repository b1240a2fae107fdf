-- Version 9 -> 10: uvlm.precision (the vortex-lattice kernel's terms,
-- double or mixed; mixed is the default from this version on).  Runs and
-- sweeps stored before it were computed in double precision: their
-- snapshots say so, so that `rerun` and `sweep resume` give the same bits.
INSERT OR IGNORE INTO run_params (run, scope, name, unit, text) SELECT id, 'case', 'uvlm.precision', '', 'double' FROM runs;
INSERT OR IGNORE INTO sweep_base (sweep, scope, name, unit, text) SELECT id, 'case', 'uvlm.precision', '', 'double' FROM sweeps;
