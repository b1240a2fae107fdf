# tests/cli/test_metrics.sh - a run's metrics through the binary: the
# Jetstar's phugoid measured against `modes long`, the settling time
# against the envelope's, the same metrics for a run continued, not
# stored, or left by a killed process; NULL with the reason for a period
# the samples cannot resolve; a flapping case script's cycle means;
# `plot runs` and sqlite3 by name.
. tests/lib.sh
command -v sqlite3 >/dev/null || { not_ok "sqlite3 shell installed (scripts/deps.sh)"; done_testing; }
J="$TOP/data/jetstar.dmf"
db=$TMPD/m.db
# metric TEXT KIND VAR: the cell of the (last) table `metrics` printed.
metric() {
    printf '%s\n' "$1" | awk -v k="$2" -v v="$3" 'BEGIN { n = split("final mean min max amp rms period freq zeta settle", K, " ")
        for (i = 1; i <= n; i++) col[K[i]] = i + 2 } $1 == v { c = $col[k] } END { print c }'
}

# The phugoid excited with amplitude 0.01 for 600 s (7 periods): its
# period and damping ratio from the peaks of uB against the eigenvalue of
# the linear model (0.5 % and 5 %: the nonlinear run differs by the
# square of the amplitude).
run_dmf -q --db "$db" "$J" -c 'modes long; excite phugoid 0.01; run 600; metrics; metrics 1 uB vB'
assert_rc "metrics after a run" 0
T=$(printf '%s\n' "$OUT" | awk '$1 == "phugoid" { print $6 }')
zeta=$(printf '%s\n' "$OUT" | awk '$1 == "phugoid" { print $4 }')
thalf=$(printf '%s\n' "$OUT" | awk '$1 == "phugoid" { print $7 }')
assert_rel "period_uB: the phugoid period of modes long to 0.5 %" "$(metric "$OUT" period uB)" "$T" 0.005
assert_rel "zeta_uB: its damping ratio to 5 %" "$(metric "$OUT" zeta uB)" "$zeta" 0.05
assert_rel "freq_uB = 1 / period_uB" "$(metric "$OUT" freq uB)" "$(awk -v t="$T" 'BEGIN { print 1 / t }')" 0.005
assert_match "the window: the last whole period of the phugoid" "$OUT" \
    "^# run 1 \(jetstar-cruise, complete\): over t = 518\.[0-9]+ \.\. 600 s \(the last whole cycle, 81\.[0-9]+ s: the oscillation of "
assert_match "one row per variable, every kind" "$(printf '%s\n' "$OUT" | sed -n '/^# variable/,/^# -/p')" \
    "^  uB	m/s	-136\.2[0-9]*	-136\.3[0-9]*	(-?[0-9.e-]+	){4}81\.2[0-9]*	0\.0123[0-9]*	0\.055[0-9]*	[0-9.]+$"
assert_match "another model's outputs have no row" "$(printf '%s\n' "$OUT" | awk '$1 == "CLw"')" "^$"
assert_match "a constant: no period, and why" "$OUT" "^# period, freq, zeta of vB: constant: no oscillation$"
assert_eq "a constant settles at once" "$(metric "$OUT" settle vB)" 0
assert_rel "sqlite3 finds them by name" "$(sqlite3 "$db" "SELECT value FROM metrics WHERE run = 1 AND name = 'period_uB'")" \
    "$(metric "$OUT" period uB)" 1e-6
assert_eq "NULL where not measured" "$(sqlite3 "$db" "SELECT count(*) FROM metrics WHERE run = 1 AND name = 'period_vB' AND value IS NULL")" 1
assert_eq "units" "$(sqlite3 "$db" "SELECT group_concat(unit, ' ') FROM metrics WHERE run = 1 AND name IN ('amp_alpha', 'freq_q', 'settle_q', 'zeta_q') ORDER BY name")" "deg Hz s "

# The same run in two halves, and not stored: the same metrics.
run_dmf -q --db "$db" "$J" -c 'excite phugoid 0.01; run 300; run 300'
assert_eq "a continued run: the same metrics as one run" \
    "$(sqlite3 "$db" "SELECT count(*) FROM metrics a JOIN metrics b ON a.name = b.name WHERE a.run = 1 AND b.run = 2 AND a.value IS NOT b.value")" 0
run_dmf -q --db "$db" "$J" -c 'set store.runs off; excite phugoid 0.01; run 600; metrics uB'
assert_match "not stored: from the samples in memory" "$OUT" "^# the current run \(not stored; samples from t = 0 s\): over t = 518\."
assert_eq "not stored: the same values" "$(metric "$OUT" period uB) $(metric "$OUT" settle uB)" \
    "$(sqlite3 "$db" "SELECT printf('%.7g %.7g', (SELECT value FROM metrics WHERE run = 1 AND name = 'period_uB'), (SELECT value FROM metrics WHERE run = 1 AND name = 'settle_uB'))")"

# A run whose process was killed (made so: its row 'running' with a writer
# that is gone, its metrics the final values of a chunk): they are computed
# from its stored samples when the file is next opened.
gone=$(sh -c 'echo $$')
sqlite3 "$db" "UPDATE runs SET status = 'running', writer_pid = $gone, writer_start = 1 WHERE id = 2;
               DELETE FROM metrics WHERE run = 2 AND name NOT LIKE 'final%'"
run_dmf -q --db "$db" -c 'runs'
assert_eq "a killed run: interrupted" "$(sqlite3 "$db" "SELECT status FROM runs WHERE id = 2")" interrupted
assert_eq "a killed run: its metrics from the stored samples, as a finished run's" \
    "$(sqlite3 "$db" "SELECT count(*), sum(abs(a.value - b.value) > 1e-9 * abs(b.value)), sum((a.value IS NULL) != (b.value IS NULL)) FROM metrics a JOIN metrics b ON a.name = b.name WHERE a.run = 1 AND b.run = 2")" \
    "$(sqlite3 "$db" "SELECT count(*) FROM metrics WHERE run = 1")|0|0"

# metrics.tol 0.5 %: uB leaves the band for the last time at a peak of the
# envelope 0.01 u0 exp(-sigma t) above 0.005 u0: in the half period
# before t_half.
run_dmf -q --db "$db" "$J" -c 'set metrics.tol 0.5; excite phugoid 0.01; run 600; metrics uB'
settle=$(metric "$OUT" settle uB)
assert_lt "settle_uB at tol 0.5 %: after t_half - T/2" "$(awk -v h="$thalf" -v t="$T" 'BEGIN { print h - t / 2 - 2 }')" "$settle"
assert_lt "settle_uB at tol 0.5 %: before t_half" "$settle" "$(awk -v h="$thalf" 'BEGIN { print h + 2 }')"
assert_eq "the run's tol is in its snapshot" "$(sqlite3 "$db" "SELECT value || ' ' || unit FROM run_params WHERE run = 3 AND name = 'metrics.tol'")" "0.5 %"

# A period shorter than 8 samples cannot be measured: NULL, and why.
run_dmf -q --db "$db" "$J" -c 'set store.dt 0.5; excite short-period 0.01; run 20; metrics q'
assert_match "the short period at 5 samples a period: not measured" "$OUT" \
    "^# period, freq, zeta of q: no oscillation of at least 8 samples a period \(a faster one needs a smaller store.dt or store.every\)$"
run_dmf -q --db "$db" "$J" -c 'modes long; set store.dt 0.02; excite short-period 0.01; run 20; metrics q'
assert_rel "the short period at 129 samples a period" "$(metric "$OUT" period q)" \
    "$(printf '%s\n' "$OUT" | awk '$1 == "short-period" { print $6 }')" 0.005

# A flapping case script (case 5, h0/c = 0.5, shortened to 9 s at a
# quarter chord a step): the means over the last flapping period, which
# are the trapezoids of the stored samples over [5, 9] s.
printf 'case use drone-glide\nset dt 0.0025\n' > "$TMPD/fast.dmf"
sed 's/^set tend 200$/set tend 9/' "$TOP/scripts/thesis/case5.dmf" > "$TMPD/case5.dmf"
run_dmf -q --db "$TMPD/f.db" "$TOP/data/drone.dmf" "$TMPD/fast.dmf" "$TMPD/case5.dmf"
assert_rc "scripts/thesis/case5.dmf (9 s) runs" 0
assert_match "case 5: over the last flapping period" "$OUT" \
    "^# run 1 \(thesis-case5, complete\): over t = 5 \.\. 9 s \(the last whole cycle, 4 s: the flapping period\)$"
for v in alpha vT gamma; do
    assert_rel "case 5: mean_$v, the time average over the last flapping period" "$(metric "$OUT" mean $v)" \
        "$(sqlite3 "$TMPD/f.db" "SELECT sum((t - pt) * ($v + pv) / 2) / 4 FROM (SELECT t, $v, lag(t) OVER (ORDER BY step) AS pt,
            lag($v) OVER (ORDER BY step) AS pv FROM samples WHERE run = 1 AND t > 5 - 1e-9) WHERE pt IS NOT NULL")" 1e-6
done
assert_lt "case 5: the flapping moves alpha (amp_alpha > 0.1 deg)" 0.1 "$(metric "$OUT" amp alpha)"

# plot runs over any metric; errors.
cd "$TMPD" || exit 1
run_dmf -q --db "$db" -c 'plot runs settle_uB,period_uB vs metrics.tol run 1 run 3 script s.gp'
assert_rc "plot runs settle_uB vs metrics.tol" 0
assert_match "plot runs: the runs' metrics in the data" "$(cat s.gp)" "^0\.1[0-9]* 51[0-9.]* 81\.2"
assert_match "plot runs: the other tol" "$(cat s.gp)" "^0\.5 1[0-9][0-9][0-9.]* 81\.2"
run_dmf -q --db "$db" -c 'plot runs average_uB vs dt last 1'
assert_match "plot runs: an unknown metric" "$ERR" "unknown metric 'average_uB' \(KIND_VAR: final, mean, "
run_dmf -q --db "$db" -c 'metrics 1 nosuch'
assert_match "metrics: an unknown variable" "$ERR" "metrics: unknown variable 'nosuch' \(\`help variables\` lists them\); usage: metrics \[ID\] \[VAR\.\.\.\]"
run_dmf -q --db "$db" -c 'metrics 99'
assert_match "metrics: an unknown run" "$ERR" "has no run 99"
run_dmf -q --db "$db" -c 'metrics'
assert_match "metrics: no run yet" "$ERR" "metrics: no run yet"
done_testing
