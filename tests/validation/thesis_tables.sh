# tests/validation/thesis_tables.sh - scripts/thesis/tables.dmf prints the
# thesis' tables 4.2 to 4.5: four tables of ours, each with its rows and the
# seed's values after it, and ours consistent with the physics they state
# (a steady glide's tan(gamma) = -1/(L/D), the orderings the seed draws from
# them).  Run at dt = 0.0025 s (a quarter chord per step, as in uvlm.sh) to
# keep the suite fast; the numbers at the thesis' dt are in the man page.
. tests/lib.sh
printf 'case use drone-glide\nset dt 0.0025\n' > "$TMPD/fast.dmf"
run_dmf --db "$TMPD/t.db" -q "$TOP/data/drone.dmf" "$TMPD/fast.dmf" "$TOP/scripts/thesis/tables.dmf"
assert_rc "scripts/thesis/tables.dmf runs" 0
for t in 4.2 4.3 4.4 4.5; do
    assert_match "table $t is printed" "$OUT" "^# Table $t: "
done
# table TABLE METRIC: that row's values (one per run, then the difference)
table() {
    printf '%s\n' "$OUT" | awk -F '\t' -v t="# Table $1:" -v m="  $2" '
        index($0, "# Table ") == 1 { on = index($0, t) == 1 }
        on && $1 == m { for (i = 3; i <= NF; i++) printf "%s%s", $i, i < NF ? " " : "\n" }'
}
cell() { table "$1" "$2" | awk -v k="$3" '{ print $k }'; }
assert_eq "table 4.2 has the seed's rows" \
    "$(printf '%s\n' "$OUT" | awk -F '\t' '/^# Table 4.2/ { on = 1; next } /^# Table/ { on = 0 } on && /^  final_/ { printf "%s ", $1 }')" \
    "  final_alpha   final_vT   final_CZB   final_CXB   final_CZI   final_CXI   final_LD   final_gamma "
assert_match "the seed's values follow it" "$OUT" "^#   L/D           11.5430    3.7412    6.8660$"
for k in 1 2 3; do
    g=$(cell 4.2 final_gamma $k)
    ld=$(cell 4.2 final_LD $k)
    tg=$(awk -v g="$g" 'BEGIN { printf "%.15g", -sin(g * 3.14159265358979 / 180) / cos(g * 3.14159265358979 / 180) }')
    assert_rel "table 4.2, case $k: a steady glide, tan(-gamma) = 1/(L/D) (1e-6)" "$tg" "$(awk -v l="$ld" 'BEGIN { printf "%.15g", 1 / l }')" 1e-6
    assert_close "table 4.2, case $k: CXI = 0 in a steady glide" "$(cell 4.2 final_CXI $k)" 0 1e-9
done
assert_lt "table 4.2: the tail at -2.58 deg trims at a larger alpha than at -1 deg (case 2 < case 3)" \
    "$(cell 4.2 final_alpha 2)" "$(cell 4.2 final_alpha 3)"
assert_lt "table 4.2: and slower (case 3 < case 2)" "$(cell 4.2 final_vT 3)" "$(cell 4.2 final_vT 2)"
assert_lt "table 4.5: the computed drag is lower, L/D higher than the constant drag's (the seed: 6.87 < 10.99)" \
    "$(cell 4.5 final_LD 1)" "$(cell 4.5 final_LD 2)"
assert_close "table 4.5: the same tail, about the same alpha (the seed: equal to 4 digits; 0.05 deg)" \
    "$(cell 4.5 final_alpha 1)" "$(cell 4.5 final_alpha 2)" 0.05
# Tables 4.3 and 4.4: the flights oscillate and settle within the 200 s.
# The seed orders the periods case 1 > 2 > 3, but its case 1 flew table
# C.3's dimensional Mq (SEED ERRATA): a phugoid's period grows with the
# speed, so here the option-2 cases order as their trimmed speeds.
for k in 1 2 3; do
    p=$(cell 4.3 period_uB $k)
    assert_rel "table 4.3, case $k: f = 1/T" "$(cell 4.3 freq_uB $k)" "$(awk -v p="$p" 'BEGIN { printf "%.15g", 1 / p }')" 1e-9
    assert_lt "table 4.3, case $k: a phugoid (period over 5 s)" 5 "$p"
    assert_lt "table 4.3, case $k: it settles within the 200 s" "$(cell 4.3 settle_uB $k)" 200
done
assert_lt "table 4.3: case 3 flies slower than case 2 (table 4.2) ..." "$(cell 4.2 final_vT 3)" "$(cell 4.2 final_vT 2)"
assert_lt "... and its period is shorter" "$(cell 4.3 period_uB 3)" "$(cell 4.3 period_uB 2)"
assert_eq "table 4.4's CD = const column is table 4.3's case 3" "$(cell 4.4 period_uB 1)" "$(cell 4.3 period_uB 3)"
assert_rel "table 4.4: the computed drag hardly changes the period (the seed: 0.06 %; 1 %)" \
    "$(cell 4.4 period_uB 2)" "$(cell 4.4 period_uB 1)" 0.01
assert_lt "table 4.4: but it settles later (the seed: 58 s and 74 s)" "$(cell 4.4 settle_uB 1)" "$(cell 4.4 settle_uB 2)"
done_testing
