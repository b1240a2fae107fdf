#!/bin/sh
# scripts/check-layers.sh - the layers of the source tree, checked (`make
# check` runs it as one test; TAP lines "ok - ..." / "not ok - ...").
#
#   core < aero < model < sim < analysis < store, plot < run < cli
#
# 1. No file of a layer includes a header of a higher layer: src/LAYER/*.c
#    and *.h belong to LAYER, include/dmf/*.h to the layer of the table
#    HEADER_LAYERS below.  store and plot are peers: neither includes the other.
# 2. The files of src/cli do not call each other in a circle: file A calls
#    file B when A's object ($BUILD/src/cli/A.o) has an undefined symbol
#    that B's object defines as a function (nm: U against T).  A cycle is
#    reported with the files in it.
#
# Exceptions: KNOWN_VIOLATIONS, one a line, "include FILE HEADER | reason"
# or "call FILE FILE | reason".  Each one still present is reported as
# "ok - ... # TODO known violation"; one no longer found says so (remove it
# from the list); any other violation fails.  Run from the top of the tree
# after a build (`make` builds the objects); BUILD names the build directory.

KNOWN_VIOLATIONS='
'

# Layer of each public header.
HEADER_LAYERS='
vec.h core
frames.h core
state.h core
stepper.h core
descriptor.h core
clock.h core
progress.h core
team.h core
aero.h aero
aero_linear.h aero
wing.h aero
uvlm.h aero
uvlm_tree.h aero
model.h model
inputs.h model
param.h model
units.h model
sim.h sim
vars.h sim
wind.h sim
atmosphere.h model
analysis.h analysis
trim.h analysis
trim_modes.h analysis
metrics.h analysis
store.h store
plot.h plot
run.h run
'

# Rank of each layer (peers share a rank).
LAYER_RANKS='
core 1
aero 2
model 3
sim 4
analysis 5
store 6
plot 6
run 7
cli 8
'

cd "$(dirname "$0")/.." || exit 1
BUILD=${BUILD:-build}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failed=0
ok() { echo "ok - $1"; }
not_ok() { echo "not ok - $1"; failed=1; }

printf '%s\n' "$KNOWN_VIOLATIONS" | awk -F'|' 'NF >= 2 {
    split($1, w, " "); r = $2; sub(/^ +/, "", r); print w[1], w[2], w[3], r }' >"$tmp/known"
printf '%s\n' "$LAYER_RANKS" | awk 'NF == 2' >"$tmp/ranks"
printf '%s\n' "$HEADER_LAYERS" | awk 'NF == 2' >"$tmp/headers"
: >"$tmp/seen"

# known KIND A B: the reason when A -> B is a known violation; status 1 if not.
known() { awk -v k="$1" -v a="$2" -v b="$3" '$1 == k && $2 == a && $3 == b {
    $1 = $2 = $3 = ""; sub(/^ +/, ""); print; f = 1 } END { exit !f }' "$tmp/known"; }
rank() { awk -v l="$1" '$1 == l { print $2 }' "$tmp/ranks"; }

# Every public header has a layer; every src/ directory is a layer.
for h in include/dmf/*.h; do
    grep -q "^${h##*/} " "$tmp/headers" || not_ok "layers: $h has no layer in HEADER_LAYERS of $0"
done
for d in src/*/; do
    d=${d%/}
    [ -n "$(rank "${d#src/}")" ] || not_ok "layers: $d is not a layer of LAYER_RANKS in $0"
done

# 1. Includes.  FILE LAYER: FILE's includes of higher layers, each a line
# "FILE HEADER HEADER_LAYER".
check_includes() {
    r=$(rank "$2")
    sed -n 's/^[ \t]*#[ \t]*include[ \t]*["<]\([^">]*\)[">].*/\1/p' "$1" | while read -r inc; do
        case "$inc" in
            dmf/*) l=$(awk -v h="${inc#dmf/}" '$1 == h { print $2 }' "$tmp/headers") ;;
            ../*/*) l=${inc#../}; l=${l%%/*} ;;
            *) continue ;;
        esac
        [ -n "$l" ] || continue # a header without a layer is reported above
        lr=$(rank "$l")
        if [ "${lr:-0}" -gt "$r" ] || { [ "$lr" = "$r" ] && [ "$l" != "$2" ]; }; then
            echo "$1 $inc $l"
        fi
    done
}

# report_includes WHAT: the violations in $tmp/inc, known ones as TODO.
report_includes() {
    new=0
    while read -r file inc l; do
        if why=$(known include "$file" "$inc"); then
            ok "layers: $file includes $inc ($l) # TODO known violation: $why"
            echo "include $file $inc" >>"$tmp/seen"
        else
            not_ok "layers: $file includes $inc, of the higher layer $l"
            new=1
        fi
    done <"$tmp/inc"
    [ "$new" = 0 ] && ok "layers: $1"
}

for h in include/dmf/*.h; do
    l=$(awk -v h="${h##*/}" '$1 == h { print $2 }' "$tmp/headers")
    [ -n "$l" ] && check_includes "$h" "$l"
done >"$tmp/inc"
report_includes "include/dmf/*.h include no header of a higher layer than their own"

for l in $(awk '{ print $1 }' "$tmp/ranks"); do
    [ -d "src/$l" ] || continue # a layer not written yet (src/run)
    for f in "src/$l"/*.c "src/$l"/*.h; do
        [ -f "$f" ] && check_includes "$f" "$l"
    done >"$tmp/inc"
    report_includes "src/$l/ includes no header of a higher layer than $l"
done

# 2. Calls among src/cli/*.c: edges "A B SYMBOL".
: >"$tmp/def"
: >"$tmp/undef"
missing=""
for c in src/cli/*.c; do
    o="$BUILD/src/cli/$(basename "$c" .c).o"
    if [ ! -f "$o" ]; then missing="$missing $o"; continue; fi
    nm -P -g --defined-only "$o" | awk -v f="$c" '$2 == "T" { print $1, f }' >>"$tmp/def"
    nm -P -u "$o" | awk -v f="$c" '{ print f, $1 }' >>"$tmp/undef"
done
if [ -n "$missing" ]; then
    not_ok "layers: src/cli objects to read with nm:$missing (build first: make)"
    exit 1
fi
awk 'NR == FNR { def[$1] = $2; next } ($2 in def) && def[$2] != $1 { print $1, def[$2], $2 }' \
    "$tmp/def" "$tmp/undef" | sort >"$tmp/calls"

# Known edges: reported, and left out of the graph searched for cycles.
: >"$tmp/graph"
awk '{ k = $1 " " $2; s[k] = s[k] " " $3 } END { for (k in s) print k s[k] }' "$tmp/calls" | sort |
    while read -r a b syms; do
        if why=$(known call "$a" "$b"); then
            ok "layers: $a calls $b ($syms) # TODO known violation: $why"
            echo "call $a $b" >>"$tmp/seen"
        else
            echo "$a $b $syms" >>"$tmp/graph"
        fi
    done

# Cycles: the strongly connected components (Tarjan) of the remaining
# graph, each shown as one circle through its files.
awk '
function visit(v,    i, w) {
    idx[v] = low[v] = ++n; stack[++sp] = v; on[v] = 1
    for (i = 1; i <= deg[v]; i++) {
        w = adj[v, i]
        if (!(w in idx)) { visit(w); if (low[w] < low[v]) low[v] = low[w] }
        else if (on[w] && idx[w] < low[v]) low[v] = idx[w]
    }
    if (low[v] == idx[v]) {
        ns++; size = 0
        do { w = stack[sp--]; on[w] = 0; comp[w] = ns; size++ } while (w != v)
        csize[ns] = size; croot[ns] = v
    }
}
# circle(s): a path from s back to s inside its component (breadth first).
function circle(s,    q, h, t, u, i, w, par, path) {
    h = t = 1; q[1] = s
    while (h <= t) {
        u = q[h++]
        for (i = 1; i <= deg[u]; i++) {
            w = adj[u, i]
            if (comp[w] != comp[s]) continue
            if (w == s) { path = s; for (; u != s; u = par[u]) path = u " -> " path; return s " -> " path }
            if (!(w in par)) { par[w] = u; q[++t] = w }
        }
    }
}
{ adj[$1, ++deg[$1]] = $2; node[$1]; node[$2] }
END {
    for (v in node) if (!(v in idx)) visit(v)
    for (c = 1; c <= ns; c++) if (csize[c] > 1) {
        files = ""
        for (v in comp) if (comp[v] == c) files = files " " v
        print circle(croot[c]) " (all of" files " are on circles)"
    }
}' "$tmp/graph" >"$tmp/cycles"
if [ -s "$tmp/cycles" ]; then
    while read -r cyc; do
        not_ok "layers: the files of src/cli call each other in a circle: $cyc"
    done <"$tmp/cycles"
    echo "#   calls outside KNOWN_VIOLATIONS (caller callee functions):"
    sed 's/^/#     /' "$tmp/graph"
else
    ok "layers: the files of src/cli call each other in no circle (known violations aside)"
fi

# Known violations that are gone.
while read -r kind a b why; do
    grep -qx "$kind $a $b" "$tmp/seen" ||
        ok "layers: known violation no longer found, remove it from KNOWN_VIOLATIONS: $kind $a $b"
done <"$tmp/known"
exit $failed
