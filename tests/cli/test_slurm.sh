# tests/cli/test_slurm.sh - a sweep on Slurm: the job scripts `sweep ...
# slurm DIR` writes, then (as root) a private single-node Slurm cluster
# started here (Debian's munged, slurmctld and slurmd; slurm.conf and
# state in the test's directory, other ports than a real cluster's),
# `sweep ... slurm DIR submit`, and DIR/sweep.db checked point by point
# against the same sweep run locally; the daemons stopped by their pids.
. tests/lib.sh
q() { sqlite3 "$1" "$2"; }
SWEEP="sweep CDconst 0.01,0.02,0.03,0.04 trim run 5" # each point trimmed, then run

# ---- the job scripts (no cluster needed) -------------------------------------------
run_dmf --db "$TMPD/w.db" -c "source drone.dmf; $SWEEP name drag slurm $TMPD/w slurm.partition short slurm.account proj7"
assert_rc "sweep ... slurm DIR writes the job scripts" 0
assert_match "it says what it wrote and how to submit it" "$OUT" \
    "^sweep 1: wrote $TMPD/w/session.dmf, sweep.sbatch \(4 tasks of up to 1 points\) and merge.sbatch; submit"
assert_eq "DIR holds the session's script and the two job scripts, nothing else" \
    "$(ls "$TMPD/w" | tr '\n' ' ')" "merge.sbatch session.dmf sweep.sbatch "
S=$(cat "$TMPD/w/sweep.sbatch")
assert_match "one array task per point" "$S" "^#SBATCH --array=1-4$"
assert_match "--cpus-per-task" "$S" "^#SBATCH --cpus-per-task=1$"
assert_match "--time estimated (whole minutes, at least 5)" "$S" "^#SBATCH --time=[0-9]+$"
assert_match "--mem estimated" "$S" "^#SBATCH --mem=[0-9]+M$"
assert_match "--time counts the points' trims" "$S" "^# point and [0-9.e-]+ s for its trim, three times over"
assert_match "the slurm.partition option" "$S" "^#SBATCH --partition=short$"
assert_match "the slurm.account option" "$S" "^#SBATCH --account=proj7$"
assert_match "each task writes a database of its own" "$S" "--db $TMPD/w/part-\\\$SLURM_ARRAY_TASK_ID.db $TMPD/w/session.dmf"
assert_match "each task runs its points of the same sweep (its uuid)" "$S" \
    "\"sweep CDconst 0.01,0.02,0.03,0.04 trim run 5 name drag uuid [0-9a-f]{32} jobs .* points \\\$first-\\\$last\""
assert_match "the merge job merges the parts into DIR/sweep.db" "$(cat "$TMPD/w/merge.sbatch")" \
    "--db $TMPD/w/sweep.db -c \"db merge \\\$\\*\""
assert_eq "the sweep is recorded here too, with its directory" \
    "$(q "$TMPD/w.db" "SELECT points, status, slurm_dir FROM sweeps")" "4|running|$TMPD/w"
assert_eq "the session script rebuilds the vehicle and case exactly: a run from it is bit-identical" \
    "$("$DMF" -q --db :memory: "$TMPD/w/session.dmf" -c 'run 5; print x z theta uB')" \
    "$("$DMF" -q --db :memory: -c 'source drone.dmf; run 5; print x z theta uB')"
run_dmf --db "$TMPD/w.db" -c "set slurm.time 2:00:00; source drone.dmf; $SWEEP slurm $TMPD/w2"
assert_match "slurm.time sets --time" "$(cat "$TMPD/w2/sweep.sbatch")" "^#SBATCH --time=2:00:00$"
run_dmf --db "$TMPD/w.db" -c "source drone.dmf; sweep CDconst 0.01:0.02:1001 run 0.01 slurm $TMPD/big"
assert_match "more points than array tasks: chunks of points per task" "$(cat "$TMPD/big/sweep.sbatch")" \
    "^#SBATCH --array=1-501$"
run_dmf --db "$TMPD/w.db" -c "source drone.dmf; $SWEEP slurm $TMPD/w"
assert_match "a directory that holds a sweep is refused" "$ERR" "already holds a sweep \(sweep.sbatch\): use another directory"
run_dmf --db "$TMPD/w.db" -c "source drone.dmf; $SWEEP slurm '$TMPD/a b'"
assert_match "a directory with blanks is refused" "$ERR" "no blanks, quotes or shell characters"
run_dmf --db "$TMPD/w.db" -c "source drone.dmf; $SWEEP slurm.time soon slurm $TMPD/w3"
assert_match "a bad slurm.time" "$ERR" "slurm.time 'soon' is not a Slurm time"
run_dmf --db "$TMPD/w.db" -c "source drone.dmf; $SWEEP submit"
assert_match "submit without slurm DIR" "$ERR" "submit goes after slurm DIR"

# ---- a real cluster ----------------------------------------------------------------
skip() { echo "ok - # SKIP the Slurm cluster test: $1"; done_testing; }
[ "$(id -u)" -eq 0 ] || skip "not root (starting munged, slurmctld and slurmd needs root)"
for d in munged slurmctld slurmd; do [ -x /usr/sbin/$d ] || skip "/usr/sbin/$d is not installed (scripts/deps.sh)"; done
command -v sbatch >/dev/null || skip "sbatch is not installed (scripts/deps.sh)"
id munge >/dev/null 2>&1 || skip "there is no munge user (the munge package makes it)"

C=$TMPD/cluster
stop_cluster() { # by the pids in their pid files: slurmd, slurmctld, then munged
    for f in slurmd.pid slurmctld.pid munge/munged.pid; do
        [ -s "$C/$f" ] || continue
        pid=$(cat "$C/$f")
        kill "$pid" 2>/dev/null
        i=0; while kill -0 "$pid" 2>/dev/null && [ $i -lt 50 ]; do sleep 0.1; i=$((i + 1)); done
    done
}
trap 'stop_cluster; rm -rf "$TMPD"' EXIT
chmod 755 "$TMPD" # munged: every directory up to its socket reachable by all
mkdir -p "$C/munge" "$C/msock" "$C/state" "$C/spool"
chown munge:munge "$C/munge" "$C/msock"
chmod 700 "$C/munge"
dd if=/dev/urandom of="$C/munge/munge.key" bs=1024 count=1 2>/dev/null
chown munge:munge "$C/munge/munge.key" && chmod 400 "$C/munge/munge.key"
su -s /bin/sh munge -c "/usr/sbin/munged --key-file=$C/munge/munge.key --socket=$C/msock/munge.socket \
    --pid-file=$C/munge/munged.pid --log-file=$C/munge/munged.log --seed-file=$C/munge/munged.seed"
# Ports of our own (from our pid), away from a real cluster's 6817/6818.
port=$((30000 + ($$ % 10000) * 2))
host=$(hostname -s)
cat >"$C/slurm.conf" <<EOF
ClusterName=dmftest$$
SlurmctldHost=$host
AuthType=auth/munge
AuthInfo=socket=$C/msock/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
StateSaveLocation=$C/state
SlurmdSpoolDir=$C/spool
SlurmctldPidFile=$C/slurmctld.pid
SlurmdPidFile=$C/slurmd.pid
SlurmctldLogFile=$C/slurmctld.log
SlurmdLogFile=$C/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
ReturnToService=2
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
NodeName=$host CPUs=$(nproc) RealMemory=$(awk '/MemTotal/ { print int($2 / 2048) }' /proc/meminfo) State=UNKNOWN
PartitionName=dmf Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
SLURM_CONF=$C/slurm.conf; export SLURM_CONF
/usr/sbin/slurmctld -f "$C/slurm.conf" && /usr/sbin/slurmd -f "$C/slurm.conf"
i=0
while ! sinfo -h -o %T 2>/dev/null | grep -q idle && [ $i -lt 150 ]; do sleep 0.2; i=$((i + 1)); done
if sinfo -h -o %T 2>/dev/null | grep -q idle; then ok "the private cluster is up: its node is idle"
else not_ok "the private cluster is up" "$(tail -5 "$C/slurmctld.log" "$C/slurmd.log" "$C/munge/munged.log" 2>&1)"; done_testing; fi

"$DMF" -q --db "$TMPD/local.db" -c "source drone.dmf; $SWEEP jobs 2"
D=$TMPD/run
run_dmf --db "$TMPD/cl.db" -c "source drone.dmf; $SWEEP slurm $D submit"
assert_rc "sweep ... slurm DIR submit" 0
assert_match "it submits the array and the merge job and says their ids" "$OUT" \
    "^sweep 1: submitted job array [0-9]+ \(4 tasks\) and merge job [0-9]+;"
jobs=$(q "$TMPD/cl.db" "SELECT slurm_jobs FROM sweeps WHERE id = 1")
assert_match "the job ids are recorded with the sweep" "$jobs" "^[0-9]+,[0-9]+$"
run_dmf --db "$TMPD/cl.db" -c "sweep status 1"
assert_match "sweep status asks Slurm" "$OUT" "^queue: "
# Wait for both jobs to leave the queue (at most 3 minutes).
i=0
while [ -n "$(squeue -h -j "$jobs" 2>/dev/null)" ] && [ $i -lt 900 ]; do sleep 0.2; i=$((i + 1)); done
assert_eq "the jobs ran and ended" "$(squeue -h -j "$jobs" 2>/dev/null)" ""
assert_eq "DIR/sweep.db holds every point, complete" \
    "$(q "$D/sweep.db" "SELECT s.points, s.status, (SELECT count(*) FROM sweep_points WHERE status = 'complete') FROM sweeps s")" \
    "4|complete|4"
assert_eq "one part file per task" "$(ls "$D" | grep -c '^part-[0-9]*\.db$')" 4
for k in 1 2 3 4; do
    a=$(q "$TMPD/local.db" "SELECT run FROM sweep_points WHERE point = $k")
    b=$(q "$D/sweep.db" "SELECT run FROM sweep_points WHERE point = $k")
    n=$(q "$D/sweep.db" "SELECT count(*) FROM sample_state WHERE run = $b")
    same=$(sqlite3 "$D/sweep.db" "ATTACH '$TMPD/local.db' AS l; SELECT count(*) FROM sample_state s JOIN l.sample_state t
        ON t.step = s.step WHERE s.run = $b AND t.run = $a AND s.t IS t.t AND s.x IS t.x AND s.z IS t.z AND s.uI IS t.uI
        AND s.wI IS t.wI AND s.q IS t.q AND s.q1 IS t.q1 AND s.q2 IS t.q2 AND s.FxI IS t.FxI AND s.FzI IS t.FzI AND s.M IS t.M")
    final=$(sqlite3 "$D/sweep.db" "ATTACH '$TMPD/local.db' AS l; SELECT count(*) FROM run_state s JOIN l.run_state t
        ON t.i = s.i WHERE s.run = $b AND t.run = $a AND s.value = t.value")
    assert_eq "point $k on the cluster is bit-identical to the local sweep's ($n samples, the final state)" \
        "$same $final" "$n 13"
done
run_dmf --db "$TMPD/cl.db" -c "sweep status 1"
assert_match "sweep status: the parts" "$OUT" "^parts: 4 of 4 points done \(0 failed\) in 4 part files$"
assert_match "sweep status: the merged file" "$OUT" "^merged: $D/sweep.db holds 4 of 4 points done"
run_dmf -q --db "$TMPD/cl.db" -c "db merge $D/sweep.db; sweeps"
assert_match "db merge DIR/sweep.db completes the sweep here" "$OUT" "^  1	-	4	4	0	0	complete	"
stop_cluster
gone=1
for f in slurmd.pid slurmctld.pid munge/munged.pid; do kill -0 "$(cat "$C/$f")" 2>/dev/null && gone=0; done
assert_eq "the daemons are stopped" "$gone" 1
done_testing
