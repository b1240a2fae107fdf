# tests/cli/test_tables.sh - the tables people read (runs, run show,
# compare, show case, show derivatives, watch): tab-separated when stdout
# is a file or pipe, aligned in columns on a terminal (the binary run under
# script(1), which gives it a pseudo-terminal); integers as integers;
# compare prints only what differs, with a difference column.
. tests/lib.sh
DB=$TMPD/tables.db
TAB=$(printf '\t')
CR=$(printf '\r')
NL='
'
if ! command -v script >/dev/null 2>&1; then
    not_ok "script(1) is installed (util-linux: bsdutils)" "script not found in PATH=$PATH"
    done_testing
fi

# on_tty ARGS...: the binary with a terminal as stdout (script's pty);
# sets OUT (without the terminal's carriage returns) and RC.
on_tty() {
    _cmd="'$DMF'"
    for _a in "$@"; do _cmd="$_cmd '$_a'"; done
    script -q -e -c "$_cmd </dev/null 2>'$TMPD/tty.err'" /dev/null </dev/null >"$TMPD/tty.out"
    RC=$?
    OUT=$(tr -d "$CR" < "$TMPD/tty.out")
    ERR=$(cat "$TMPD/tty.err")
}

# edges K START|END TEXT: the distinct start (or end) columns of the K-th
# cell of each line of TEXT, after the two characters that start a line
# ("# " or blanks); cells are two or more blanks apart, as the aligned
# layout puts them.  One number: the column is aligned.
edges() {
    printf '%s\n' "$3" | awk -v k="$1" -v which="$2" '{
        line = substr($0, 3); pos = 0; n = 0
        while (match(line, /[^ ]+( [^ ]+)*/)) {
            s = pos + RSTART; e = s + RLENGTH - 1; n++
            if (n == k) { print (which == "START" ? s : e); break }
            pos = e; line = substr(line, RSTART + RLENGTH)
        }
    }' | sort -u | tr '\n' ' '
}
# aligned NAME K START|END TEXT: the K-th column lines up in every line.
aligned() {
    _e=$(edges "$2" "$3" "$4")
    case "$_e" in *" "?*) not_ok "$1" "column $2 has its ${3} at columns $_e in:" "$4" ;;
                  "") not_ok "$1" "no column $2 in:" "$4" ;;
                  *) ok "$1" ;; esac
}

# Two runs that differ in dt and in a setting that changes no number (the
# default case falls from z = 0: stop.ground off, the point is the tables).
run_dmf -q --db "$DB" -c 'set stop.ground off; set dt 0.0001; run 1' -c 'set plot.width 900; set dt 0.1; reset; run 0.2'
assert_rc "two runs stored" 0

# --- runs ---------------------------------------------------------------------------
run_dmf -q --db "$DB" -c 'runs'
assert_eq "runs, not a terminal: the header, tab-separated" "$(printf '%s\n' "$OUT" | head -1)" \
    "# id${TAB}case${TAB}vehicle${TAB}stepper${TAB}aero${TAB}dt[s]${TAB}t_end[s]${TAB}steps${TAB}status${TAB}wall[s]${TAB}started_at"
assert_match "runs, not a terminal: integers as integers (t_end 1, 10000 steps), tab-separated" "$OUT" \
    "^  1${TAB}default${TAB}default${TAB}ab2${TAB}none${TAB}0.0001${TAB}1${TAB}10000${TAB}complete${TAB}[0-9.e-]+${TAB}[0-9T:Z-]+$"
on_tty --db "$DB" -c 'runs'
assert_rc "runs on a terminal: exit status 0" 0
assert_no_match "runs on a terminal: no tabs" "$OUT" "$TAB"
assert_match "runs on a terminal: the header aligned over its columns" "$OUT" \
    "^# id  case     vehicle  stepper  aero   dt\[s\]  t_end\[s\]  steps  status    wall\[s\]  started_at$"
assert_match "runs on a terminal: numbers right-aligned, text left" "$OUT" \
    "^   1  default  default  ab2      none  0\.0001         1  10000  complete  "
assert_match "runs on a terminal: a shorter number under a longer one" "$OUT" \
    "^   2  default  default  ab2      none     0\.1       0\.2      2  complete  "

# --- compare ----------------------------------------------------------------------------
run_dmf -q --db "$DB" -c 'compare 1 2'
assert_rc "compare 1 2: exit status 0" 0
nparams=$(sqlite3 "$DB" "SELECT count(*) FROM run_params WHERE run = 1")
nmetrics=$(sqlite3 "$DB" "SELECT count(*) FROM metrics WHERE run = 1")
# dt and plot.width differ; the metrics that differ are counted by sqlite3.
ndiff_m=$(sqlite3 "$DB" "SELECT count(*) FROM metrics a JOIN metrics b ON b.name = a.name AND b.run = 2 WHERE a.run = 1 AND a.value IS NOT b.value")
assert_eq "compare, not a terminal: the parameters that differ, with B - A in their unit" \
    "$(printf '%s\n' "$OUT" | sed -n '1,4p')" \
    "# parameters that differ${NL}# parameter${TAB}unit${TAB}run 1${TAB}run 2${TAB}run 2 - run 1${NL}  session.plot.width${TAB}px${TAB}800${TAB}900${TAB}100${NL}  case.dt${TAB}s${TAB}0.0001${TAB}0.1${TAB}0.0999"
assert_match "compare: a metric that differs, with its difference" "$OUT" "^  final_t${TAB}s${TAB}1${TAB}0.2${TAB}-0.8$"
assert_eq "compare: only the metrics that differ (as sqlite3 counts them)" \
    "$(printf '%s\n' "$OUT" | awk '/^# metrics that differ/ { on = 1 } on && /^  / { n++ } END { print n + 0 }')" "$ndiff_m"
assert_eq "compare: one last line counts the rows left out" "$(printf '%s\n' "$OUT" | tail -1)" \
    "# left out: $((nparams - 2)) parameters and $((nmetrics - ndiff_m)) metrics equal in every run (\`compare 1 2 all\` lists them)"
run_dmf -q --db "$DB" -c 'compare 1 2 all'
assert_eq "compare ... all: every parameter and metric, no line left out" \
    "$(printf '%s\n' "$OUT" | grep -c '^  ')" "$((nparams + nmetrics))"
assert_match "compare ... all: an equal row has a difference of 0" "$OUT" "^  vehicle.m${TAB}kg${TAB}1${TAB}1${TAB}0$"
assert_match "compare ... all: a text parameter has no difference" "$OUT" "^  case.aero${TAB}${TAB}none${TAB}none${TAB}-$"
assert_no_match "compare ... all: no left-out line" "$OUT" "^# left out"
on_tty --db "$DB" -c 'compare 1 2'
assert_eq "compare on a terminal: aligned, numbers right-aligned" "$(printf '%s\n' "$OUT" | sed -n '1,4p')" \
"# parameters that differ
# parameter           unit   run 1  run 2  run 2 - run 1
  session.plot.width  px       800    900            100
  case.dt             s     0.0001    0.1         0.0999"
# Three runs: the difference is the largest minus the smallest.
run_dmf -q --db "$DB" -c 'set stop.ground off; set plot.width 700; set dt 0.1; run 0.2; compare 1 2 3'
assert_match "compare of three runs: a max - min column" "$OUT" "^# parameter${TAB}unit${TAB}run 1${TAB}run 2${TAB}run 3${TAB}max - min$"
assert_match "compare of three runs: max - min of 800, 900, 700" "$OUT" "^  session.plot.width${TAB}px${TAB}800${TAB}900${TAB}700${TAB}200$"
run_dmf -q --db "$DB" -c 'compare 1 all'
assert_eq "compare ID all: one id is refused in one line" "$ERR" "-c:1: compare: at least two run ids; usage: compare ID ID... [all | METRIC...]"
# Named metrics: only those rows, in the order given, equal or not; last and last-N name runs.
run_dmf -q --db "$DB" -c 'compare last-2 last final_t final_z final_theta'
assert_rc "compare last-2 last METRIC...: exit status 0" 0
assert_eq "compare ... METRIC...: the runs by id (last-2 is 1, last is 3), the metrics in the order given" \
    "$(printf '%s\n' "$OUT" | cut -f1-2)" "# metric${TAB}unit${NL}  final_t${TAB}s${NL}  final_z${TAB}m${NL}  final_theta${TAB}deg"
assert_match "compare ... METRIC...: a row with its values and difference" "$OUT" "^  final_t${TAB}s${TAB}1${TAB}0.2${TAB}-0.8$"
run_dmf -q --db "$DB" -c 'compare 1 2 final_nothing'
assert_eq "compare ... METRIC: an unknown metric in one line" "$ERR" \
    "-c:1: compare: no run of these has a metric 'final_nothing' (\`metrics ID\` lists a run's)"
run_dmf -q --db "$DB" -c 'run show last-9'
assert_eq "last-N beyond the stored runs: one line" "$ERR" \
    "-c:1: last-9: the database has only 3 stored runs (last is the newest, last-1 the one before)"
run_dmf -q --db "$DB" -c 'metrics last t'
assert_match "metrics last: the newest run's" "$OUT" "^# run 3 "

# --- run show ---------------------------------------------------------------------------
run_dmf -q --db "$DB" -c 'run show 1'
assert_match "run show, not a terminal: the record, integers as integers" "$OUT" \
    "^  1${TAB}default${TAB}default${TAB}ab2${TAB}none${TAB}0.0001${TAB}1${TAB}10000${TAB}0${TAB}complete${TAB}-${TAB}"
assert_match "run show: an integer parameter is an integer (plot.width 800, not 800.0)" "$OUT" \
    "^  session${TAB}plot.width${TAB}800${TAB}px$"
on_tty --db "$DB" -c 'run show 1'
assert_no_match "run show on a terminal: no tabs" "$OUT" "$TAB"
M=$(printf '%s\n' "$OUT" | awk '/^# metric/ { on = 1 } /^# scope/ { on = 0 } on')
aligned "run show on a terminal: metric values right-aligned" 2 END "$M"
aligned "run show on a terminal: units left-aligned" 3 START "$(printf '%s\n' "$M" | grep -v '  -$')"
P=$(printf '%s\n' "$OUT" | awk '/^# scope/ { on = 1 } on')
aligned "run show on a terminal: parameter names left-aligned" 2 START "$P"

# --- show case, show derivatives ------------------------------------------------------------
run_dmf -c 'show case'
assert_match "show case, not a terminal: name, value, help tab-separated" "$OUT" "^  dt${TAB}0.001 s${TAB}# time step$"
on_tty -c 'show case'
assert_no_match "show case on a terminal: no tabs" "$OUT" "$TAB"
C=$(printf '%s\n' "$OUT" | sed 1d)
aligned "show case on a terminal: the values line up" 2 START "$C"
aligned "show case on a terminal: the help lines up" 3 START "$C"
on_tty data/jetstar.dmf -c 'show derivatives'
assert_no_match "show derivatives on a terminal: no tabs" "$OUT" "$TAB"
T=$(printf '%s\n' "$OUT" | sed 1d)
aligned "show derivatives on a terminal: non-dimensional values right-aligned" 2 END "$T"
aligned "show derivatives on a terminal: dimensional names left-aligned" 3 START "$T"
aligned "show derivatives on a terminal: dimensional values right-aligned" 4 END "$T"
aligned "show derivatives on a terminal: units left-aligned" 5 START "$T"
assert_match "show derivatives on a terminal: a row as printed" "$OUT" "^  Cmq +-0\.82  Mq +-19133\.763  kg m\^2/s  computed$"

# --- watch ---------------------------------------------------------------------------------
on_tty -c 'set stop.ground off; set dt 0.1; set init.uI -12.5; watch t x uI every 5; step 10'
W=$OUT
assert_no_match "watch on a terminal: no tabs" "$W" "$TAB"
assert_lines "watch on a terminal: header and 3 lines" "$W" 4
assert_eq "watch on a terminal: every line as wide as the header" \
    "$(printf '%s\n' "$W" | awk '{ print length($0) }' | sort -u | wc -l | tr -d ' ')" 1
aligned "watch on a terminal: t right-aligned under its name" 1 END "$W"
aligned "watch on a terminal: x right-aligned under its name" 2 END "$W"
aligned "watch on a terminal: uI right-aligned under its name" 3 END "$W"
assert_match "watch on a terminal: the header names the units" "$W" "^# +t\[s\] +x\[m\] +uI\[m/s\]$"
done_testing
