#!/bin/sh
# vehicle and case: new, copy, use, list, show, delete; `show` of parameters
# (NAME..., all, vehicle, case, settings) and the bare `show`; the data files.
. tests/lib.sh
# How many parameters each scope has, from the table itself (help parameters).
NV=$("$DMF" -c 'help parameters' | awk '$2 == "vehicle"' | grep -c '')
NC=$("$DMF" -c 'help parameters' | awk '$2 == "case"' | grep -c '')
# The session setting that keeps every N-th step (record.every, being renamed store.every).
EVERY=$("$DMF" -c 'help parameters' | awk '$1 ~ /^(record|store)\.every$/ { print $1; exit }')
NL='
'

# --- vehicle ------------------------------------------------------------------
run_dmf -c 'vehicle list'
assert_eq "vehicle list: a fresh session has the vehicle 'default', in use" "$OUT" "* default"
run_dmf -c 'vehicle new a; vehicle list'
assert_rc "vehicle new: exit status 0" 0
assert_eq "vehicle new: adds and selects it" "$OUT" "  default${NL}* a"
run_dmf -c 'vehicle new a; set m 5; vehicle new b; show m; vehicle use a; show m'
assert_eq "vehicle new starts from defaults; use selects" "$OUT" "m = 1 kg${NL}m = 5 kg"
run_dmf -c 'vehicle new a; set m 5; set Cmw -0.5; vehicle copy a b; vehicle list; show m Cmw; set m 6; vehicle use a; show m; vehicle use b; show m'
assert_rc "vehicle copy: exit status 0" 0
assert_eq "vehicle copy: duplicates, selects the copy; editing it leaves the original" "$OUT" \
    "  default${NL}  a${NL}* b${NL}m = 5 kg${NL}Cmw = -0.5${NL}m = 5 kg${NL}m = 6 kg"
run_dmf -c 'vehicle new a; vehicle copy default d2; vehicle list'
assert_eq "vehicle copy: from a vehicle not in use" "$OUT" "  default${NL}  a${NL}* d2"
run_dmf -c 'vehicle new a; vehicle new b; vehicle use default; vehicle delete a; vehicle list'
assert_rc "vehicle delete: exit status 0" 0
assert_eq "vehicle delete: removes it" "$OUT" "* default${NL}  b"
run_dmf -c 'vehicle new a; vehicle new b; set m 9; vehicle delete a; vehicle list; show m'
assert_eq "vehicle delete of one before the current keeps the current" "$OUT" "  default${NL}* b${NL}m = 9 kg"
run_dmf -c 'vehicle new a; vehicle delete default; vehicle list; vehicle new default; vehicle list'
assert_eq "vehicle delete default, then a new 'default'" "$OUT" "* a${NL}  a${NL}* default"
run_dmf -c 'vehicle new a; vehicle use a; vehicle list'
assert_eq "vehicle use of the current one" "$OUT" "  default${NL}* a"
run_dmf -c 'vehicle new a.b_c-9; vehicle list'
assert_eq "vehicle names take letters, digits, _ - ." "$OUT" "  default${NL}* a.b_c-9"
n63=$(awk 'BEGIN { for (i = 0; i < 63; i++) printf "n" }')
run_dmf -c "vehicle new $n63; vehicle list"
assert_eq "vehicle names of 63 characters" "$OUT" "  default${NL}* $n63"

run_dmf -c 'vehicle new a; set m 2.5; set Cmq -3; vehicle show'
assert_rc "vehicle show: exit status 0" 0
assert_eq "vehicle show: title names it, in use" "$(printf '%s\n' "$OUT" | head -1)" "vehicle a (in use)"
assert_lines "vehicle show: title and the $NV vehicle parameters" "$OUT" $((NV + 1))
assert_match "vehicle show: m with unit and help" "$OUT" "^  m	2\.5 kg	# mass$"
assert_match "vehicle show: Cmq" "$OUT" "^  Cmq	-3	# option 1: non-dimensional derivative \(FM axes\)$"
assert_match "vehicle show: Mq auto" "$OUT" "^  Mq	auto	# option 1: dimensional derivative; auto = computed from Cmq$"
assert_no_match "vehicle show: no case parameters" "$OUT" "^  (dt|aero|init\.)"
run_dmf -c 'vehicle new a; set m 2.5; vehicle use default; vehicle show a'
assert_eq "vehicle show NAME: another vehicle's title" "$(printf '%s\n' "$OUT" | head -1)" "vehicle a"
assert_match "vehicle show NAME: its values, not the current ones" "$OUT" "^  m	2\.5 kg	"

# --- case ------------------------------------------------------------------------
run_dmf -c 'case list'
assert_eq "case list: a fresh session has the case 'default', in use" "$OUT" "* default"
run_dmf -c 'case new c1; set dt 0.5; case new c2; show dt; case use c1; show dt; case list'
assert_rc "case new/use: exit status 0" 0
assert_eq "case new starts from defaults; use selects" "$OUT" "dt = 0.001 s${NL}dt = 0.5 s${NL}  default${NL}* c1${NL}  c2"
run_dmf -c 'case new c1; set dt 0.5; set aero linear; case copy c1 c2; set dt 0.25; case use c1; show dt aero; case use c2; show dt aero'
assert_rc "case copy: exit status 0" 0
assert_eq "case copy: duplicates; editing the copy leaves the original" "$OUT" \
    "dt = 0.5 s${NL}aero = linear${NL}dt = 0.25 s${NL}aero = linear"
run_dmf -c 'case new c1; case new c2; case delete c1; case list'
assert_eq "case delete" "$OUT" "  default${NL}* c2"
run_dmf -c 'case new c1; set tend 7; case show'
assert_eq "case show: title" "$(printf '%s\n' "$OUT" | head -1)" "case c1 (in use)"
assert_lines "case show: title and the $NC case parameters" "$OUT" $((NC + 1))
assert_match "case show: tend" "$OUT" "^  tend	7 s	# end time of \`run\` without a TIME$"
assert_match "case show: init.theta in deg" "$OUT" "^  init.theta	0 deg	# initial pitch angle"
assert_no_match "case show: no vehicle parameters" "$OUT" "^  (m|Ix|Cmq)[[:space:]]"
run_dmf -c 'case new c1; set tend 7; case use default; case show c1'
assert_eq "case show NAME: title" "$(printf '%s\n' "$OUT" | head -1)" "case c1"
assert_match "case show NAME: its values" "$OUT" "^  tend	7 s	"
run_dmf -c 'vehicle new same; case new same; vehicle list; case list'
assert_eq "vehicles and cases have separate names" "$OUT" "  default${NL}* same${NL}  default${NL}* same"

# --- show ---------------------------------------------------------------------------
run_dmf -c 'show'
assert_eq "show: current vehicle and case" "$OUT" "vehicle default, case default"
run_dmf -c 'vehicle new v; case new c; set stop.ground off; step 3; show'
assert_eq "show: with a run, its time and steps" "$OUT" "vehicle v, case c, t = 0.003 s after 3 steps"
run_dmf -c "show m dt $EVERY init.theta stepper Zw"
assert_rc "show NAME...: exit status 0" 0
assert_eq "show NAME...: one line each, with units" "$OUT" \
    "m = 1 kg${NL}dt = 0.001 s${NL}$EVERY = 0${NL}init.theta = 0 deg${NL}stepper = ab2${NL}Zw = auto"
run_dmf -c 'show vehicle'
assert_eq "show vehicle: title" "$(printf '%s\n' "$OUT" | head -1)" "vehicle default"
assert_lines "show vehicle: its parameters" "$OUT" $((NV + 1))
run_dmf -c 'show case'
assert_eq "show case: title" "$(printf '%s\n' "$OUT" | head -1)" "case default"
assert_lines "show case: its parameters" "$OUT" $((NC + 1))
run_dmf -c 'show settings'
assert_eq "show settings: title" "$(printf '%s\n' "$OUT" | head -1)" "settings"
assert_match "show settings: store.every, 0 by default" "$OUT" "^  store\.every	0	# N > 0: keep every N-th step "
assert_match "show settings: store.dt, auto by default" "$OUT" "^  store\.dt	auto	# simulated time between the samples "
run_dmf -c 'show store.*; set store.every 10; show store.*'
assert_match "show store.*: store.dt rules by default" "$OUT" "^# store\.dt rules: one sample every 0\.02 s of flight \(auto for this vehicle and case\) and the last state$"
assert_match "show store.*: store.every rules when set" "$OUT" "^# store\.every rules: one step in 10 is kept \(and the last\); store\.dt is ignored$"
run_dmf -c 'show st*.d?'
assert_eq "show PATTERN: every parameter it matches" "$OUT" "store.dt = auto${NL}# store.dt rules: one sample every 0.02 s of flight (auto for this vehicle and case) and the last state"
run_dmf -c 'show nothing.*'
assert_eq "show PATTERN: no match is an error" "$ERR" "-c:1: no parameter matches 'nothing.*' (\`help parameters\` lists them)"
run_dmf -c 'show settings'
assert_match "show settings: which of them rules" "$OUT" "^# store\.dt rules: one sample every 0\.02 s of flight \(auto for this vehicle and case\) and the last state$"
assert_no_match "show settings: no vehicle or case parameters" "$OUT" "^  (m|dt)[[:space:]]"
run_dmf -c 'show all'
assert_rc "show all: exit status 0" 0
assert_eq "show all: vehicle, case and settings sections" \
    "$(printf '%s\n' "$OUT" | grep -v '^  \|^# ')" "vehicle default${NL}case default${NL}settings"
assert_eq "show all: the vehicle parameters, then the case parameters" \
    "$(printf '%s\n' "$OUT" | awk '/^[a-z]/ { k = $1 } /^  / { n[k]++ } END { print n["vehicle"], n["case"] }')" "$NV $NC"

# --- the data files -----------------------------------------------------------------
run_dmf -c 'source data/jetstar.dmf; vehicle list; case list; show m Czw u0 aero stepper dt init.uI'
assert_rc "data/jetstar.dmf loads" 0
assert_eq "data/jetstar.dmf: vehicle, case and values" "$OUT" \
    "  default${NL}* jetstar${NL}  default${NL}* jetstar-cruise${NL}m = 17329 kg${NL}Czw = -5.2${NL}u0 = 136.33 m/s${NL}aero = linear${NL}stepper = ab2${NL}dt = 0.001 s${NL}init.uI = -136.33 m/s"
assert_eq "data/jetstar.dmf: nothing on stderr" "$ERR" ""
run_dmf data/drone.dmf -c 'vehicle list; case list; show m Czq CDconst dt tend init.uI'
assert_rc "data/drone.dmf loads as a FILE" 0
assert_eq "data/drone.dmf: vehicle, case and values" "$OUT" \
    "  default${NL}* drone${NL}  default${NL}* drone-glide${NL}m = 2 kg${NL}Czq = -10.706${NL}CDconst = 0.0141${NL}dt = 0.00065 s${NL}tend = 200 s${NL}init.uI = -20 m/s"
run_dmf data/jetstar.dmf data/drone.dmf -c 'vehicle use jetstar; case use jetstar-cruise; show m; vehicle list'
assert_eq "both data files in one session" "$OUT" "m = 17329 kg${NL}  default${NL}* jetstar${NL}  drone"
run_dmf data/jetstar.dmf data/jetstar.dmf
assert_rc "loading a data file twice is an error" 1
assert_match "loading a data file twice: the name exists" "$ERR" \
    "^data/jetstar.dmf:[0-9]+: a vehicle named 'jetstar' exists already$"
assert_lines "loading a data file twice: one line on stderr" "$ERR" 1

done_testing
