#!/bin/sh
# Options, where commands come from (FILE..., -c, standard input), their
# order, echo, help and quit/exit.
. tests/lib.sh
D=tests/cli/data
NL='
'
TAB=$(printf '\t')

# --- --version, --help, unknown options -------------------------------------
version=$(sed -n 's/^VERSION *:= *//p' Makefile)
run_dmf --version
assert_rc "--version: exit status 0" 0
assert_eq "--version: prints 'dymoflaps VERSION' (VERSION of the Makefile)" "$OUT" "dymoflaps $version"
assert_eq "--version: nothing on stderr" "$ERR" ""

run_dmf --help
assert_rc "--help: exit status 0" 0
assert_match "--help: first line is the usage" "$(printf '%s\n' "$OUT" | head -1)" \
    '^usage: dymoflaps \[FILE\.\.\.\] \[-c COMMANDS\] \[-i\] \[-q\] (.* )?\[--version\] \[--help\]$'
for opt in "FILE\.\.\." "-c COMMANDS" "-i " "-q " "--version" "--help"; do
    assert_match "--help: explains $opt" "$OUT" "^  $opt"
done
assert_eq "--help: nothing on stderr" "$ERR" ""
help_text=$OUT
run_dmf -h
assert_rc "-h: exit status 0" 0
assert_eq "-h: same text as --help" "$OUT" "$help_text"

run_dmf --bogus
assert_rc "unknown option: exit status 2" 2
assert_eq "unknown option: names it on the first line of stderr" \
    "$(printf '%s\n' "$ERR" | head -1)" "dymoflaps: unknown option '--bogus'"
assert_match "unknown option: usage follows on stderr" "$ERR" "^usage: dymoflaps "
assert_eq "unknown option: nothing on stdout" "$OUT" ""
run_dmf -x -c 'echo should-not-run'
assert_rc "unknown short option: exit status 2" 2
assert_eq "unknown short option: no command runs" "$OUT" ""
run_dmf -c
assert_rc "-c without COMMANDS: exit status 2" 2
assert_eq "-c without COMMANDS: message" "$ERR" "dymoflaps: -c needs COMMANDS"

# --- FILE... -------------------------------------------------------------------
run_dmf $D/one.dmf $D/two.dmf
assert_rc "two scripts: exit status 0" 0
assert_eq "two scripts run in order, sharing one session (comments, blank lines skipped)" \
    "$OUT" "one${NL}two${NL}  default${NL}* from-one"
assert_eq "two scripts: nothing on stderr" "$ERR" ""
run_dmf $D/two.dmf $D/one.dmf
assert_eq "scripts run in the order given" "$OUT" "two${NL}* default${NL}one"

# --- -c ----------------------------------------------------------------------------
run_dmf -c 'echo a; echo b;echo c'
assert_rc "-c: exit status 0" 0
assert_eq "-c: ';' separates commands" "$OUT" "a${NL}b${NL}c"
run_dmf -c 'echo "x;y"; echo z'
assert_eq "-c: ';' inside double quotes is kept" "$OUT" "x;y${NL}z"
run_dmf -c "echo l1${NL}echo l2"
assert_eq "-c: a newline separates commands too" "$OUT" "l1${NL}l2"
run_dmf -c 'echo first' -c 'echo second'
assert_eq "several -c run in order" "$OUT" "first${NL}second"
run_dmf -c 'vehicle list' $D/one.dmf -c 'echo last'
assert_eq "FILE runs before -c, wherever -c is on the line" "$OUT" "one${NL}  default${NL}* from-one${NL}last"
run_dmf -c 'vehicle new v1; set m 3' -c 'show m'
assert_eq "-c: the session carries over between -c options" "$OUT" "m = 3 kg"
run_dmf -c ''
assert_rc "-c '': exit status 0" 0
assert_eq "-c '': no output" "$OUT$ERR" ""

# --- -q ----------------------------------------------------------------------------
run_dmf -q -c 'echo quiet'
assert_rc "-q: exit status 0" 0
assert_eq "-q: only the command's output" "$OUT" "quiet"
assert_eq "-q: nothing on stderr" "$ERR" ""

# --- standard input ------------------------------------------------------------
STDIN="echo from-stdin${NL}vehicle new s1${NL}vehicle list${NL}" run_dmf
unset STDIN
assert_rc "stdin: exit status 0" 0
assert_eq "stdin: commands are read when it is not a terminal, no banner" \
    "$OUT" "from-stdin${NL}  default${NL}* s1"
assert_eq "stdin: nothing on stderr" "$ERR" ""
STDIN="echo no-newline-at-end" run_dmf
unset STDIN
assert_eq "stdin: a last line without newline runs" "$OUT" "no-newline-at-end"
STDIN="echo from-stdin${NL}" run_dmf -c 'echo from-c'
unset STDIN
assert_eq "stdin is not read when -c is given" "$OUT" "from-c"
STDIN="echo from-stdin${NL}" run_dmf $D/two.dmf
unset STDIN
assert_eq "stdin is not read when FILE is given" "$OUT" "two${NL}* default"
STDIN="echo s-1${NL}exit${NL}echo s-2${NL}" run_dmf
unset STDIN
assert_rc "stdin: exit: status 0" 0
assert_eq "stdin: exit stops reading" "$OUT" "s-1"

# --- quit / exit ------------------------------------------------------------
run_dmf -c 'echo q1; quit; echo q2'
assert_rc "quit: exit status 0" 0
assert_eq "quit: later commands do not run" "$OUT" "q1"
run_dmf -c 'echo e1; exit; echo e2' -c 'echo e3'
assert_rc "exit: exit status 0" 0
assert_eq "exit: later commands and -c options do not run" "$OUT" "e1"
run_dmf $D/quit.dmf $D/one.dmf -c 'echo never'
assert_rc "quit in a script: exit status 0" 0
assert_eq "quit in a script: the rest of it, later scripts and -c do not run" "$OUT" "before-quit"
run_dmf -c "source $D/quit.dmf; echo never"
assert_eq "quit in a sourced script leaves the program" "$OUT" "before-quit"
run_dmf -c 'quit now'
assert_rc "quit with an argument is an error" 1
assert_eq "quit with an argument: usage" "$ERR" "-c:1: quit: wrong number of arguments; usage: quit"

# --- echo -----------------------------------------------------------------------
run_dmf -c 'echo a    b'
assert_eq "echo: words joined by one blank" "$OUT" "a b"
run_dmf -c 'echo "a    b"  c'
assert_eq "echo: double quotes keep blanks" "$OUT" "a    b c"
run_dmf -c 'echo'
assert_eq "echo without arguments: an empty line" "$OUT" ""
assert_lines "echo without arguments: exactly one line" "$(cat "$TMPD/out"; echo x)" 2
run_dmf -c 'echo shown # hidden'
assert_eq "echo: '#' starts a comment" "$OUT" "shown"
run_dmf -c 'echo "# kept" a#b'
assert_eq "echo: '#' inside quotes or inside a word is text" "$OUT" "# kept a#b"
run_dmf -c 'echo pre"mid dle"post'
assert_eq "echo: quotes inside a word group" "$OUT" "premid dlepost"

# --- help ------------------------------------------------------------------------
run_dmf -c help
assert_rc "help: exit status 0" 0
assert_eq "help: first line" "$(printf '%s\n' "$OUT" | head -1)" \
    "Commands (\`help COMMAND\` for one; also \`help parameters|variables|steppers|aero|frames\`):"
commands="vehicle case set show run step reset print watch modes excite compare source echo help quit exit"
help_list=$OUT
# One line per command of the table (more may be added) plus the title.
listed=$(printf '%s\n' "$help_list" | awk 'NR > 1 { print $1 }')
assert_lines "help: one line per command plus the title" "$help_list" $(($(printf '%s\n' "$listed" | grep -c '') + 1))
assert_no_match "help: every line but the title lists a command" \
    "$(printf '%s\n' "$help_list" | sed 1d)" '^([^ ]|  [^a-z])' 
for c in $commands; do
    assert_match "help lists $c" "$help_list" "^  $c +[a-z]"
    run_dmf -c "help $c"
    assert_rc "help $c: exit status 0" 0
    assert_match "help $c: usage line" "$(printf '%s\n' "$OUT" | head -1)" "^usage: $c( |$)"
    assert_match "help $c: summary and details follow" "$(printf '%s\n' "$OUT" | sed -n 2p)" '[a-z].*\.$'
done
run_dmf -c 'help set'
assert_eq "help set: usage" "$(printf '%s\n' "$OUT" | head -1)" "usage: set NAME VALUE [UNIT]"
assert_match "help set: explains rad" "$OUT" "set init.theta 0.1 rad"
run_dmf -c 'help watch'
assert_eq "help watch: usage" "$(printf '%s\n' "$OUT" | head -1)" "usage: watch VAR... [every N] | watch off"

run_dmf -c 'help steppers'
assert_rc "help steppers: exit status 0" 0
assert_lines "help steppers: five steppers" "$OUT" 5
assert_eq "help steppers: names and orders" "$(printf '%s\n' "$OUT" | awk '{ printf "%s:%s ", $1, $3 }')" \
    "euler:1 ab2:2 ab3:3 ab4:4 rk4:4 "
run_dmf -c 'help aero'
assert_lines "help aero: four models" "$OUT" 4
assert_eq "help aero: none, linear, uvlm, constant" "$(printf '%s\n' "$OUT" | awk '{ printf "%s ", $1 }')" "none linear uvlm constant "
run_dmf -c 'help frames'
assert_rc "help frames: exit status 0" 0
assert_eq "help frames: title" "$(printf '%s\n' "$OUT" | head -1)" "Frames (seed section 2.1.1):"
for f in inertial body wing FM; do assert_match "help frames: $f" "$OUT" "^  $f "; done
assert_match "help frames: R takes inertial to body" "$OUT" "v_B = R v_I"

run_dmf -c 'help variables'
assert_rc "help variables: exit status 0" 0
# The 37 variables of the core issue and those of the inputs and the wind,
# then the outputs of the aero models: the wing variables of option 2, the
# constant model's force.
assert_eq "help variables: the core list, then the models' outputs" \
    "$(printf '%s\n' "$OUT" | awk '{ printf "%s ", $1 }')" \
    "t x y z uI vI wI uB vB wB p q r q1 q2 q3 q4 phi theta psi alpha gamma vT FxI FyI FzI FxB FyB FzB L M N CL CD CM CXI CZI CXB CZB LD de da dr thrust flap_f flap_h0 flap_theta0 flap_thetaM flap_phase wxI wyI wzI vG gammaG rho Tair pair a mach CLw CDw CMw wake heave wpitch GammaTE Fconst "
NVARS=$(printf '%s\n' "$OUT" | grep -c '')
assert_match "help variables: z is up, in m, inertial" "$OUT" "^  z +m +inertial +CG position along Z \(up\)$"
assert_match "help variables: q in deg/s, body" "$OUT" "^  q +deg/s +body "
assert_match "help variables: CL without unit" "$OUT" "^  CL +- +wind "
# Every listed variable can be printed: one tab-separated line, one field each
# (a comma list: there are more variables than the 64 words of a line).
vars=$(printf '%s\n' "$OUT" | awk '{ printf "%s%s", (NR > 1 ? "," : ""), $1 }')
run_dmf -c "print $vars"
assert_rc "print of every listed variable: exit status 0" 0
assert_eq "print of every listed variable: one tab-separated field each" \
    "$(printf '%s\n' "$OUT" | awk -F"$TAB" '{ print NF }')" "$NVARS"

run_dmf -c 'help parameters'
assert_rc "help parameters: exit status 0" 0
assert_match "help parameters: m with scope, help and range" "$OUT" \
    "^  m +vehicle mass; 0 < value <= 1e\+09 kg$"
assert_match "help parameters: dt" "$OUT" "^  dt +case +time step; 0 < value <= 10 s$"
assert_match "help parameters: stepper choices" "$OUT" \
    "^  stepper +case +time integrator; one of: euler ab2 ab3 ab4 rk4$"
assert_match "help parameters: aero choices" "$OUT" "^  aero +case +aerodynamic model; one of: none linear uvlm constant$"
assert_match "help parameters: auto derivatives" "$OUT" \
    "^  Zw +vehicle .*auto = computed from Czw; auto, or -1e\+12 <= value <= 1e\+12 kg/s$"
assert_match "help parameters: record.every (or store.every) is an integer setting" "$OUT" \
    "^  (record|store).every +session .*0 <= value <= 1000000000 \(an integer\)$"
assert_match "help parameters: init.theta in deg" "$OUT" "^  init.theta +case .*-90 <= value <= 90 deg$"
# The same parameters as `show all`, in the same order.
params=$(printf '%s\n' "$OUT" | awk '{ print $1 }')
run_dmf -c 'show all'
shown=$(printf '%s\n' "$OUT" | awk '/^  / { print $1 }')
assert_eq "help parameters lists what show all shows" "$params" "$shown"

# ';' separates commands in a script's lines too, outside quotes and comments.
STDIN='echo a#b;echo c #d; echo e
set m 2; show m; frob; show dt
' run_dmf --db :memory:
unset STDIN
assert_eq "';' in a script line: commands in turn, a comment ends the line" "$OUT" "a#b${NL}c${NL}m = 2 kg"
assert_eq "';' in a script line: the first error stops the line and the script" "$ERR" "<stdin>:2: unknown command 'frob' (\`help\` lists the commands)"
# From an empty directory: the shipped vehicles by name, and the shipped
# scripts (which source jetstar.dmf) by path.
empty=$(mktemp -d "$TMPD/empty.XXXXXX")
OUT=$(cd "$empty" && "$DMF" --db :memory: -c 'source jetstar.dmf; show m; source drone.dmf; show m' 2>&1)
assert_eq "from an empty directory: source jetstar.dmf and drone.dmf find the shipped ones" "$OUT" "m = 17329 kg${NL}m = 2 kg"
OUT=$(cd "$empty" && "$DMF" --db :memory: "$TOP/scripts/validation/jetstar-spiral.dmf" 2>&1); RC=$?
assert_rc "from an empty directory: a shipped validation script runs" 0
assert_eq "from an empty directory: nothing was written there" "$(ls -A "$empty")" ""
done_testing
