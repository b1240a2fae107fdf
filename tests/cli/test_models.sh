#!/bin/sh
# A model is one file plus one registry row: the constant-force aero model
# (src/aero/aero_constant.c) owns two parameters and one output variable,
# and they appear in help, set/show, print, the store and the man page
# without any other file naming them.  Also: the outputs of a model that
# did not fly are NaN at the prompt and NULL in the database.
. tests/lib.sh
NL='
'
run_dmf -c 'help parameters'
assert_match "help parameters: constant.Fx, a vehicle parameter in N" "$OUT" \
    "^  constant\.Fx +vehicle +aero constant: force along X body .*-1e\+09 <= value <= 1e\+09 N$"
assert_match "help parameters: constant.Fz" "$OUT" "^  constant\.Fz +vehicle "
run_dmf -c 'help variables'
assert_match "help variables: Fconst in N" "$OUT" "^  Fconst +N +body +magnitude of the constant force"
run_dmf -c 'help aero'
assert_match "help aero: the constant model" "$OUT" "^  constant +a constant force"
run_dmf -c 'show constant.Fx constant.Fz'
assert_eq "defaults from the model's descriptors" "$OUT" "constant.Fx = 0 N${NL}constant.Fz = 0 N"
run_dmf -c 'set constant.Fx 3 m'
assert_match "a model's parameter checks its unit" "$ERR" "constant\.Fx: .*unit 'm' cannot be converted to N"

# Constant body force, no gravity, no rotation: a = F/m exactly, and rk4 is
# exact for a quadratic x(t): x = F t^2 / (2 m), u = F t / m (round-off only).
run_dmf --db "$TMPD/m.db" -c 'set aero constant; set constant.Fx -2; set constant.Fz 1.5; set m 0.5
set g 0; set stepper rk4; set dt 0.01; run 1; print t x z uI wI Fconst'
assert_rc "aero constant runs" 0
assert_close "t = 1 s" "$(field 1 "$OUT")" 1 1e-12
assert_close "x = Fx t^2 / (2 m) = -2 m" "$(field 2 "$OUT")" -2 1e-12
assert_close "z = Fz t^2 / (2 m) = 1.5 m" "$(field 3 "$OUT")" 1.5 1e-12
assert_close "uI = Fx t / m = -4 m/s" "$(field 4 "$OUT")" -4 1e-12
assert_close "wI = Fz t / m = 3 m/s" "$(field 5 "$OUT")" 3 1e-12
assert_close "Fconst = |F| = 2.5 N (the model's output variable)" "$(field 6 "$OUT")" 2.5 1e-15
assert_eq "the store has the model's output column" \
    "$(sqlite3 "$TMPD/m.db" "SELECT count(*), min(Fconst), max(Fconst) FROM samples WHERE run = 1")" "51|2.5|2.5"
assert_eq "the store has the model's parameters" \
    "$(sqlite3 "$TMPD/m.db" "SELECT name, value, unit FROM run_params WHERE run = 1 AND name LIKE 'constant.%' ORDER BY name")" \
    "constant.Fx|-2.0|N${NL}constant.Fz|1.5|N"
run_dmf --db "$TMPD/m.db" -c 'rerun 1; print x'
assert_close "a stored run of the model reruns from its snapshot" "$OUT" -2 1e-12

# Outputs of a model that did not fly: NaN at the prompt, NULL in the store.
run_dmf --db "$TMPD/m.db" -c 'set aero none; run 0.01; print Fconst CLw'
assert_eq "another model's outputs print as nan" "$OUT" "nan${TAB:-	}nan"
assert_eq "and are NULL in the store" \
    "$(sqlite3 "$TMPD/m.db" "SELECT count(*) > 0, count(Fconst), count(CLw) FROM samples WHERE run = 3")" "1|0|0"

# The man page lists what the model declares (make man regenerates it).
man=$(cat man/dymoflaps.1)
assert_match "man page: constant.Fx" "$man" '^\.BR constant\.Fx " \(vehicle\)"$'
assert_match "man page: Fconst" "$man" '^magnitude of the constant force \(aero constant\) \[N\], body\.$'
assert_match "man page: aero constant" "$man" '^a constant force along X and Z body'
done_testing
