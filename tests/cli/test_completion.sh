#!/bin/sh
# What Tab completes after what (the completion rules of the command
# table): after a comma in a variable list, file names after `to` and the
# other file arguments, saved vehicles and cases, stored run ids and metric
# names from the database; the listing of saved vehicles and cases; "did
# you mean" for an unknown sub-command.  The prompt runs in tmux.
. tests/lib.sh
. tests/prompt.sh
DB=$TMPD/interactive.db # the database start() gives the prompt
F=$TMPD/files
mkdir -p "$F" && : >"$F/out_plot.png"

# --- did you mean, for a sub-command --------------------------------------------------
for pair in "db opne|db: unknown sub-command 'opne'; did you mean open? (one of: open close info schema delete export vacuum merge)" \
            "vehicle lsit|vehicle: unknown sub-command 'lsit'; did you mean list? (one of: new copy use list show delete)" \
            "load vehical x|load: unknown sub-command 'vehical'; did you mean vehicle? (one of: vehicle case run)" \
            "case frob x|case: unknown sub-command 'frob' (one of: new copy use list show delete)"; do
    run_dmf -q -c "${pair%%|*}"
    assert_eq "${pair%%|*}: one line, the nearest sub-command offered" "$RC $ERR" "1 -c:1: ${pair#*|}"
done

# --- vehicle list saved, case list saved ----------------------------------------------
run_dmf -q --db "$TMPD/absent.db" -c 'vehicle list saved'
assert_eq "vehicle list saved without a database file: says so, creates none" \
    "$RC $OUT|$(ls "$TMPD/absent.db" 2>/dev/null)" \
    "0 no vehicle saved: the database $TMPD/absent.db does not exist yet (\`save vehicle [NAME]\` creates it)|"
run_dmf -q --db "$TMPD/one.db" -c 'case new c1; save case; vehicle list saved'
assert_eq "vehicle list saved with none saved: says so" "$RC $OUT" \
    "0 case c1 saved to $TMPD/one.db${NL}no vehicle saved in $TMPD/one.db (\`save vehicle [NAME]\` saves the current one)"
run_dmf -q --db "$TMPD/one.db" -c 'db close; case list saved'
assert_eq "case list saved after db close: one error line" "$RC $ERR" \
    "1 -c:2: case list saved: no database open (closed with \`db close\`); \`db open FILE\` opens one"

# A database with two runs, a saved vehicle and case, and a metric that no
# fixed list has: completion must read the names from the database.
run_dmf -q --db "$DB" -c 'set aero none; set tend 0.05; run; reset; run; vehicle new jetx; save vehicle; case new cruisey; save case; save case zcase'
sqlite3 "$DB" "INSERT INTO metrics (run, name, value, unit) VALUES (1, 'zz_custom_metric', 1, '')"
run_dmf -q --db "$DB" -c 'vehicle list saved; case list saved'
assert_match "vehicle and case list saved: a header, then name and when (UTC)" "$(printf '%s\n' "$OUT" | tr '\t' '|')" \
    "^# vehicle\|saved_at
  jetx\|[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9:]{8}Z
# case\|saved_at
  cruisey\|[0-9-]{10}T[0-9:]{8}Z
  zcase\|[0-9-]{10}T[0-9:]{8}Z$"
assert_eq "vehicle and case list saved: five lines" "$(printf '%s\n' "$OUT" | wc -l)" 5

# --- completion at the prompt -------------------------------------------------------------
start a "$TMPD/ha"
if wait_for a '^dymoflaps> $'; then ok "the prompt appears"; else not_ok "the prompt appears" "$(screen a)"; fi
# tab_tab NAME TYPED: what Tab Tab after TYPED lists, in AT (the line is then cleared).
tab_tab() { seg_begin "$1"; keys "$1" -l "$2"; keys "$1" Tab; keys "$1" Tab; keys "$1" C-u; seg_end "$1"; }
# tabs_list NAME TYPED REGEX TEST: Tab Tab after TYPED lists what REGEX matches.
tabs_list() { tab_tab "$1" "$2"; assert_match "$4" "$AT" "$3"; }

completed a 'plot uB,alp' 'plot uB,alpha '
completed a 'watch t,alp' 'watch t,alpha '
seg_begin a; keys a -l 'print t,gam'; keys a Tab; enter a; seg_end a
assert_match "print takes the completed comma list" "$AT" "^0[[:space:]]+-?[0-9.]+$"
completed a 'echo a; veh' 'echo a; vehicle '
completed a 'vehicle list s' 'vehicle list saved '
completed a 'db delete r' 'db delete run '

completed a "plot z to $F/out_p" "plot z to $F/out_plot.png "
completed a "plot z vs t script $F/out_p" "plot z vs t script $F/out_plot.png "
completed a "compare linear to $F/out_p" "compare linear to $F/out_plot.png "

completed a 'load vehicle je' 'load vehicle jetx '
completed a 'load case cru' 'load case cruisey '
tabs_list a 'load case ' '^cruisey +zcase *$' "Tab Tab after load case lists the saved cases"
completed a 'run unt' 'run until '
completed a 'run until alp' 'run until alpha '
completed a 'run until alpha > 5 o' 'run until alpha > 5 or '
completed a 'run until vT < 5 an' 'run until vT < 5 and '
completed a 'set atmosphere i' 'set atmosphere isa '
completed a 'plot runs zz_' 'plot runs zz_custom_metric '
completed a 'plot runs final_x,final_alp' 'plot runs final_x,final_alpha '
completed a 'plot runs final_x, final_alp' 'plot runs final_x, final_alpha '
completed a 'plot runs final_x v' 'plot runs final_x vs '
completed a 'plot runs final_x, final_alpha v' 'plot runs final_x, final_alpha vs '
completed a 'plot runs final_x vs ten' 'plot runs final_x vs tend '
for typed in 'run show ' 'load run ' 'plot z run ' 'db export ' 'db delete run '; do
    tabs_list a "$typed" '^1 +2 *$' "Tab Tab after '$typed' lists the stored run ids"
done
tabs_list a 'rerun ' '^1 +2 +sweep *$' "Tab Tab after 'rerun ' lists the stored run ids and sweep"
tabs_list a 'compare 1 ' '^1 +2 +all *$' "Tab Tab after 'compare 1 ' lists the stored run ids and all"
tabs_list a 'compare ' '^1 +2 +linear *$' "Tab Tab after compare lists the run ids and linear"
assert_alive a "the session is still there"
send a 'quit'

# No database file: Tab offers no run id, says nothing and creates no file;
# once `db open` opens one, its ids are offered; after `db close` none again.
EXTRA_ENV="DYMOFLAPS_DB=$TMPD/none.db"
start b "$TMPD/hb"
EXTRA_ENV=
wait_for b '^dymoflaps> $'
tab_tab b 'run show '; before=$AT
at b "db open $DB"
tab_tab b 'run show '; opened=$AT
at b 'db close'
tab_tab b 'run show '; closed=$AT
assert_match "the run ids of the open database only, and no error" \
    "[$before] [$(ls "$TMPD" | grep -x none.db)] [$opened] [$closed]" '^\[\] \[\] \[1 +2 *\] \[\]$'
send b 'quit'
done_testing
