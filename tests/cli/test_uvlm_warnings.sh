#!/bin/sh
# The vortex-lattice model's warning about dt (seed: the wing moves at most
# a quarter chord per step): none at exactly a quarter chord, whatever the
# round-off of U dt / c; just past it, a travel that does not read as 0.25.
. tests/lib.sh
D="$TOP/data/drone.dmf" # chord 0.2 m: U dt = 0.05 m is a quarter chord
fly() { run_dmf --db :memory: -q "$D" -c "set aero uvlm; set motion captive; set init.uI -$1; set dt $2; step 3"; }
for p in "50 0.001" "100 0.0005" "12.5 0.004" "25 0.002" "16 0.003125" "76.923076923076934 0.00065"; do
    set -- $p
    fly "$1" "$2"
    assert_eq "U = $1 m/s, dt = $2 s (a quarter chord per step): no warning" "$RC|$ERR" "0|"
done
fly 50 0.00100001
assert_eq "a quarter chord and 4e-6 of it: warned, with the digits that show it" "$ERR" \
    "warning: the wing moved more than a quarter chord in 4 steps (up to 0.2500025 chords): the vortex-lattice model wants a smaller dt"
fly 50 0.0011
assert_match "1.1 quarter chords: the usual 3 digits" "$ERR" "in 4 steps \(up to 0\.275 chords\)"
done_testing
