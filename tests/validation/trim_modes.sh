# tests/validation/trim_modes.sh - `modes trim`: the modes of the trimmed
# flight.  Option 1: the full model's Jacobian about the trim, which for the
# Jetstar (trim = reference condition) gives the modes of `modes long` and
# `modes lat`.  Option 2: modes identified from perturbation runs, checked
# against a long run from the trim (the phugoid's period and damping).
. tests/lib.sh
PI=3.14159265358979
mode_of() { printf '%s\n' "$1" | awk -v n="$2" -v k="$3" '$1 == n { print $k }'; }

run_dmf -q --db :memory: "$TOP/data/jetstar.dmf" -c 'set aero linear; modes trim'
assert_rc "Jetstar, aero linear: modes trim runs" 0
assert_match "modes trim says how it found the modes" "$OUT" \
    "^# modes of the trimmed flight \(vT = 136.33 m/s, alpha = 0 deg, gamma = 0 deg\), aero linear: the full model's Jacobian about the trim$"
T=$OUT
run_dmf -q --db :memory: "$TOP/data/jetstar.dmf" -c 'modes long; modes lat'
L=$OUT
for m in short-period phugoid dutch-roll roll-subsidence spiral; do
    assert_rel "Jetstar: modes trim's $m has the re of modes long/lat (0.1 %)" \
        "$(mode_of "$T" $m 2)" "$(mode_of "$L" $m 2)" 0.001
    [ "$(mode_of "$L" $m 3)" = 0 ] && continue
    assert_rel "Jetstar: modes trim's $m has the im of modes long/lat (0.1 %)" \
        "$(mode_of "$T" $m 3)" "$(mode_of "$L" $m 3)" 0.001
done

# Option 2, the thesis' case-3 glide at dt = 0.0025 s (a quarter chord per
# step, as tests/validation/uvlm.sh flies it to keep the suite fast).
C3='case copy drone-glide c3; set aero uvlm; set init.theta 1.66; set tail.incidence -2.58; set dt 0.0025'
run_dmf -q --db :memory: "$TOP/data/drone.dmf" -c "$C3; modes trim"
assert_rc "case 3, aero uvlm: modes trim runs" 0
assert_match "identified: runs, window and fit residual said" "$OUT" \
    "^# modes of the trimmed flight .*aero uvlm: identified from 9 runs of 2 s, fit residual [0-9.e+-]+ %$"
res=$(printf '%s\n' "$OUT" | sed -n 's/.*fit residual \([0-9.e+-]*\) %$/\1/p')
assert_lt "the identified model reproduces the runs (fit residual below 5 %)" "$res" 5
period=$(mode_of "$OUT" phugoid 6) zeta=$(mode_of "$OUT" phugoid 4)
# The same flight from the trim with a small pitch-rate kick, 60 s: the
# phugoid's period from theta's mean crossings, its damping ratio from the
# decay of successive peaks (log decrement delta, zeta = delta / sqrt(4 pi^2 + delta^2)).
run_dmf -q --db :memory: "$TOP/data/drone.dmf" -c "$C3; trim; set init.q 0.5; set store.every 0; watch t theta every 20; run 60"
assert_rc "case 3 from the trim, kicked, 60 s" 0
fit=$(printf '%s\n' "$OUT" | awk -v pi=$PI '
    BEGIN { n = nc = np = 0 } # numeric indices from the start (mawk: an unset one is "")
    $1 ~ /^[0-9.]+$/ && $1 > 5 && $1 <= 60 { t[n] = $1; y[n] = $2; n++ } # the watched lines, 5 to 60 s
    END {
        for (i = 0; i < n; i++) m += y[i]; m /= n
        # upward crossings of the mean; each peak is the largest value between two of them
        for (i = 1; i < n; i++)
            if (y[i-1] < m && y[i] >= m) c[nc++] = t[i-1] + (t[i] - t[i-1]) * (m - y[i-1]) / (y[i] - y[i-1])
        for (k = 0; k + 1 < nc; k++) {
            top = -1e30
            for (i = 0; i < n; i++) if (t[i] > c[k] && t[i] < c[k+1] && y[i] - m > top) top = y[i] - m
            p[np++] = top
        }
        d = log(p[0] / p[np-1]) / (np - 1)
        printf "%.10g %.10g %d %d\n", (c[nc-1] - c[0]) / (nc - 1), d / sqrt(4 * pi * pi + d * d), nc, np
    }')
echo "# modes trim: phugoid period $period s, zeta $zeta; the run: $fit (period, zeta, crossings, peaks)"
assert_rel "case 3: the identified phugoid period is the run's (2 %)" "$period" "$(field 1 "$fit")" 0.02
assert_rel "case 3: the identified phugoid damping ratio is the run's (15 %)" "$zeta" "$(field 2 "$fit")" 0.15

# A flapping wing, the thesis' case 5 (scripts/thesis/case5.dmf: h0/c = 0.5,
# f = 0.25 Hz) at dt = 0.0025 s instead of its 0.00065 s, to be quick: the
# Floquet modes of the periodic trim.  The exponent continuing the phugoid
# against the metrics of an 80-s run from the trim with a pitch-rate kick
# of 0.5 deg/s (period_theta, zeta_theta: of theta's moving average over a
# flapping period).  The wing's phugoid period (9.4 s) is longer than 2 T,
# so here the branch of ln(mu) is not what the test exercises; the name is.
C5='case copy drone-glide c5; set aero uvlm; set init.theta 1.66; set tail.incidence -2.58
set flap.h0 0.1; set flap.f 0.25; set dt 0.0025'
run_dmf -q --db :memory: "$TOP/data/drone.dmf" -c "$C5; modes trim"
assert_rc "case 5, flapping: modes trim runs" 0
assert_match "Floquet: the method said" "$OUT" \
    "^# Floquet modes of the periodic trim \(period 4 s; .*the monodromy matrix from 9 perturbed periods, each after 1 warm-up cycle; exponents ln\(mu\)/T$"
assert_match "Floquet: the phugoid's multiplier printed" "$OUT" "^# phugoid +[-0-9.e]+ +[-0-9.e]+ +0\.[0-9]+$"
assert_match "Floquet: a lateral mode continued too" "$OUT" "^dutch-roll "
mu=$(printf '%s\n' "$OUT" | awk '$1 == "#" && $2 == "phugoid" { print $5 }')
re=$(mode_of "$OUT" phugoid 2)
assert_rel "Floquet: the exponent's re is ln|mu|/T" "$re" "$(awk -v m="$mu" 'BEGIN { print log(m) / 4 }')" 1e-6
period=$(mode_of "$OUT" phugoid 6) zeta=$(mode_of "$OUT" phugoid 4)
run_dmf -q --db "$TMPD/c5.db" "$TOP/data/drone.dmf" -c "$C5; trim; set init.q 0.5; run 80; metrics theta"
assert_rc "case 5 from the trim, kicked, 80 s" 0
line=$(printf '%s\n' "$OUT" | awk '$1 == "theta" && $2 == "deg"') # the metrics row, not trim's theta
echo "# Floquet phugoid: period $period s, zeta $zeta; the run's metrics: $line"
assert_rel "case 5: the Floquet phugoid's period is the run's period_theta (3 %)" "$period" "$(field 9 "$line")" 0.03
assert_rel "case 5: its damping ratio is the run's zeta_theta (15 %)" "$zeta" "$(field 11 "$line")" 0.15
done_testing
