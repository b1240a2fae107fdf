# tests/validation/free_wake.sh - the free wake (uvlm.wake free) in coupled
# flight: the drone flapping (h0 0.05 m, 4 Hz) for 0.1 s (154 steps, the
# 62-row wake full and rolling up) on an 8 x 40 lattice (2952 points, where
# the tree code is used) gives the same state with the tree code
# (uvlm.tree_tol 1e-4, the default) as with the direct sum (0) to 1e-6
# relative; on the drone's 4 x 20 (1428 points) the default is the direct
# sum itself, to the bit; a tolerance out of range is refused by name.
. tests/lib.sh
# one thread: cheap on a shared machine (threads change no bit: test_uvlm_tree.c)
export OMP_NUM_THREADS=1
fly() { # TOL NX NY
    run_dmf -q --db :memory: "$TOP/data/drone.dmf" -c "set aero uvlm; set flap.h0 0.05; \
set flap.f 4; set uvlm.wake free; set uvlm.tree_tol $1; set wing.nx $2; set wing.ny $3; \
set init.theta 1.66; run 0.1; print uI wI q theta CLw"
}
fly 0 4 20
SMALL_DIRECT=$(printf '%s\n' "$OUT" | tail -1)
fly 1e-4 4 20
assert_eq "4 x 20 (fewer than 2000 lattice points): the default tolerance takes the exact direct sum" \
    "$(printf '%s\n' "$OUT" | tail -1)" "$SMALL_DIRECT"
fly 0 8 40
assert_rc "coupled free-wake flight, direct sum" 0
DIRECT=$(printf '%s\n' "$OUT" | tail -1)
fly 1e-4 8 40
assert_rc "coupled free-wake flight, tree code" 0
TREE=$(printf '%s\n' "$OUT" | tail -1)
[ "$TREE" != "$DIRECT" ] && ok "8 x 40: the tree code ran (its state differs from the direct sum's)" ||
    not_ok "8 x 40: the tree code ran (its state differs from the direct sum's)"
i=1
for name in uI wI q theta CLw; do
    d=$(printf '%s\n' "$DIRECT" | awk -v i=$i '{ print $i }')
    t=$(printf '%s\n' "$TREE" | awk -v i=$i '{ print $i }')
    assert_rel "free wake in coupled flight: $name of the tree code vs the direct sum" "$t" "$d" 1e-6
    i=$((i + 1))
done
run_dmf -q --db :memory: "$TOP/data/drone.dmf" -c 'set uvlm.tree_tol 0.5'
assert_match "uvlm.tree_tol out of range refused" "$ERR" \
    "uvlm.tree_tol: 0.5 is out of range; allowed: 0 <= value <= 0.1"
done_testing
