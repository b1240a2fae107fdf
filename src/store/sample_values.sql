-- Every variable of a sample, derived from its row of sample_state (the
-- state and the loads) with the formulas of src/sim/vars.c and
-- src/core/quat.c, in the same order of operations so that the values are
-- those dymoflaps computes (bit for bit but for theta, phi and psi, where
-- SQLite has no hypot(): sqrt(x*x + y*y) may differ in the last bit).
-- Coefficients use the air's density at the CG (rho; for a run before
-- schema 6, NULL, the vehicle's rho) and the run's S and c (run_params,
-- exact si values).
-- The program wraps this SELECT in the view samples, whose columns are the
-- variables in `help variables` order, each + 0.0 as in vars.c (-0 shows
-- as 0) (src/store/store.c); the names ending in _ are intermediate values.
-- SQLite pastes (flattens) a level's expressions into every use above it;
-- the window function k_ in the level of the body-axis values stops that
-- there (uB would be computed some 40 times for CL and LD: 5x the reading
-- time), costs no sort (the rows come in primary-key order) and lets a
-- WHERE on run still reach the primary key of sample_state.
SELECT *,
       CASE WHEN CD = 0 THEN 0 ELSE CL / CD END AS LD
FROM (SELECT *,
             CASE WHEN qS_ > 0 THEN (CASE WHEN ez_ < 0 THEN -1 ELSE 1 END) * (FxB * ex_ + FzB * ez_) / qS_ ELSE 0 END AS CL,
             CASE WHEN qS_ > 0 THEN -(FxB * evx_ + FyB * evy_ + FzB * evz_) / qS_ ELSE 0 END AS CD,
             CASE WHEN qS_ > 0 THEN M / (qS_ * c_) ELSE 0 END AS CM,
             CASE WHEN qS_ > 0 THEN FxI / qS_ ELSE 0 END AS CXI,
             CASE WHEN qS_ > 0 THEN FzI / qS_ ELSE 0 END AS CZI,
             CASE WHEN qS_ > 0 THEN FxB / qS_ ELSE 0 END AS CXB,
             CASE WHEN qS_ > 0 THEN FzB / qS_ ELSE 0 END AS CZB
-- The lift direction: the unit velocity turned a quarter turn in the XZ
-- body plane, (-ez, 0, ex) / n, towards +Z body (its sign, above).
FROM (SELECT *,
             CASE WHEN n_ > 0 THEN -evz_ * (1 / n_) ELSE -evz_ END AS ex_,
             CASE WHEN n_ > 0 THEN evx_ * (1 / n_) ELSE evx_ END AS ez_
FROM (SELECT *, sqrt(evz_ * evz_ + evx_ * evx_) AS n_
-- Euler angles (3-2-1) of the rotation matrix; at gimbal lock all of it
-- is phi, psi = 0.  The unit velocity in body axes.
FROM (SELECT *,
             degrees(CASE WHEN hyp_ > 1e-9 THEN atan2(r12_, r22_)
                          ELSE atan2(r10_ * (CASE WHEN r02_ < 0 THEN 1 ELSE -1 END), r11_) END) AS phi,
             degrees(atan2(-r02_, hyp_)) AS theta,
             CASE WHEN hyp_ > 1e-9 THEN degrees(atan2(r01_, r00_)) ELSE 0 END AS psi,
             CASE WHEN vT > 0 THEN degrees(atan2(-waB_, -uaB_)) ELSE 0 END AS alpha,
             CASE WHEN vT > 0 THEN degrees(asin(waI_ / vT)) ELSE 0 END AS gamma,
             CASE WHEN vG > 0 THEN degrees(asin(wI / vG)) ELSE 0 END AS gammaG,
             uaB_ * (1 / vT) AS evx_, vaB_ * (1 / vT) AS evy_, waB_ * (1 / vT) AS evz_
-- Velocity and force in body axes: v_B = R v_I, and the velocity relative
-- to the air (v_I - wind); the dynamic pressure times S.
FROM (SELECT *,
             r00_ * uI + r01_ * vI + r02_ * wI AS uB,
             r10_ * uI + r11_ * vI + r12_ * wI AS vB,
             r20_ * uI + r21_ * vI + r22_ * wI AS wB,
             r00_ * FxI + r01_ * FyI + r02_ * FzI AS FxB,
             r10_ * FxI + r11_ * FyI + r12_ * FzI AS FyB,
             r20_ * FxI + r21_ * FyI + r22_ * FzI AS FzB,
             r00_ * uaI_ + r01_ * vaI_ + r02_ * waI_ AS uaB_,
             r10_ * uaI_ + r11_ * vaI_ + r12_ * waI_ AS vaB_,
             r20_ * uaI_ + r21_ * vaI_ + r22_ * waI_ AS waB_,
             sqrt(r00_ * r00_ + r01_ * r01_) AS hyp_,
             vT / a AS mach,
             row_number() OVER (PARTITION BY run ORDER BY step) AS k_,
             0.5 * rho_ * vT * vT * S_ AS qS_
-- R of the attitude quaternion (inertial -> body), the velocity relative
-- to the air (the wind wxI, wyI, wzI at the CG is stored) and the airspeed,
-- the density and the vehicle's S and c.
FROM (SELECT s.*,
             q1 * q1 - q2 * q2 - q3 * q3 + q4 * q4 AS r00_,
             2 * (q1 * q2 + q4 * q3) AS r01_,
             2 * (q1 * q3 - q4 * q2) AS r02_,
             2 * (q1 * q2 - q4 * q3) AS r10_,
             -q1 * q1 + q2 * q2 - q3 * q3 + q4 * q4 AS r11_,
             2 * (q2 * q3 + q4 * q1) AS r12_,
             2 * (q1 * q3 + q4 * q2) AS r20_,
             2 * (q2 * q3 - q4 * q1) AS r21_,
             -q1 * q1 - q2 * q2 + q3 * q3 + q4 * q4 AS r22_,
             uI - wxI AS uaI_, vI - wyI AS vaI_, wI - wzI AS waI_,
             sqrt((uI - wxI) * (uI - wxI) + (vI - wyI) * (vI - wyI) + (wI - wzI) * (wI - wzI)) AS vT,
             sqrt(uI * uI + vI * vI + wI * wI) AS vG,
             coalesce(s.rho, p_rho.si) AS rho_, p_S.si AS S_, p_c.si AS c_
FROM sample_state s
LEFT JOIN run_params p_rho ON p_rho.run = s.run AND p_rho.scope = 'vehicle' AND p_rho.name = 'rho'
LEFT JOIN run_params p_S ON p_S.run = s.run AND p_S.scope = 'vehicle' AND p_S.name = 'S'
LEFT JOIN run_params p_c ON p_c.run = s.run AND p_c.scope = 'vehicle' AND p_c.name = 'c'))))))
