-- Version 10 -> 11: the free wake's velocities in mixed precision
-- (uvlm.wake_precision, mixed by default from this version on).  Runs and
-- sweeps stored before computed them in double: their snapshots say so, so
-- that `rerun` and `sweep resume` give the same bits.
INSERT OR IGNORE INTO run_params (run, scope, name, unit, text) SELECT id, 'case', 'uvlm.wake_precision', '', 'double' FROM runs;
INSERT OR IGNORE INTO sweep_base (sweep, scope, name, unit, text) SELECT id, 'case', 'uvlm.wake_precision', '', 'double' FROM sweeps;
