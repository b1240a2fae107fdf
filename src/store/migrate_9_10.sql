-- Version 9 -> 10: the vortex-lattice kernel's precision (uvlm.precision,
-- mixed by default from this version on), the free wake on the half span of
-- a symmetric flight, and the free wake's direct sum below uvlm.tree_points
-- lattice points.  Runs and sweeps stored before were computed in double, a
-- free wake always on the full span and with the tree code whenever
-- uvlm.tree_tol > 0: their snapshots say so, so that `rerun` and
-- `sweep resume` give the same bits.
INSERT OR IGNORE INTO run_params (run, scope, name, unit, text) SELECT id, 'case', 'uvlm.precision', '', 'double' FROM runs;
INSERT OR IGNORE INTO sweep_base (sweep, scope, name, unit, text) SELECT id, 'case', 'uvlm.precision', '', 'double' FROM sweeps;
INSERT OR IGNORE INTO run_params (run, scope, name, value, unit, si) SELECT id, 'case', 'uvlm.tree_points', 0, '', 0 FROM runs;
INSERT OR IGNORE INTO sweep_base (sweep, scope, name, value, unit, si) SELECT id, 'case', 'uvlm.tree_points', 0, '', 0 FROM sweeps;
UPDATE run_params SET text = 'off' WHERE scope = 'case' AND name = 'uvlm.symmetry'
    AND run IN (SELECT run FROM run_params WHERE scope = 'case' AND name = 'uvlm.wake' AND text = 'free');
UPDATE sweep_base SET text = 'off' WHERE scope = 'case' AND name = 'uvlm.symmetry'
    AND sweep IN (SELECT sweep FROM sweep_base WHERE scope = 'case' AND name = 'uvlm.wake' AND text = 'free');
