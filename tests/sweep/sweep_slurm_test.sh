#!/usr/bin/env bash
# `upanel sweep --engine slurm` through a real Slurm (Debian slurm-wlm), a single-node cluster
# this test starts on localhost (tests/sweep/slurm_cluster.sh: munged, slurmctld and slurmd in
# a temporary directory, stopped on exit whatever happens):
#   - a 4-member sweep with one member that fails by itself gives the same sweep.csv through
#     Slurm as on this machine (timing columns aside), the failure reported with its error;
#   - a member cancelled with scancel mid-run is reported as cancelled, and --resume submits
#     only that member, which continues from its last snapshot to the loads of an
#     uninterrupted run, byte for byte;
#   - a running task that Slurm requeues (preemption) continues from its last snapshot.
# Usage: sweep_slurm_test.sh UPANEL SOURCE_DIR WORK_DIR
set -u
upanel="$(realpath "$1")"; src="$(realpath "$2")"; work="$3"
rm -rf "$work"; mkdir -p "$work"; work="$(realpath "$work")"; cd "$work" || exit 1
source "$src/tests/cases/test_lib.sh"
source "$src/tests/sweep/slurm_cluster.sh"
if [ "$(id -u)" -ne 0 ]; then echo "SKIP: the Slurm fixture starts its daemons as root (scripts/setup.sh test runs as root)"; exit 77; fi
for c in munged slurmctld slurmd sbatch squeue scancel scontrol; do
  command -v "$c" >/dev/null || { echo "FAIL: $c not found: scripts/setup.sh test installs slurm-wlm and munge"; exit 1; }
done
trap slurm_stop EXIT
mkdir -p "$work/cluster"
t0=$SECONDS
slurm_start "$work/cluster" || { echo "FAIL: the local Slurm cluster did not start"; exit 1; }
ok "a single-node Slurm cluster on localhost is up ($((SECONDS - t0)) s, $(sinfo -h -o '%c CPUs, partition %P'))"

case_file="$src/tests/sweep/pass.yaml"
offset=bodies.0.placement.position.1
# without_timing FILE: sweep.csv without its timing column (wall_s).
without_timing() { python3 -c 'import csv,sys
r=list(csv.reader(open(sys.argv[1]))); i=r[0].index("wall_s")
print("\n".join(",".join(x[:i]+x[i+1:]) for x in r))' "$1"; }
column() { python3 -c 'import csv,sys; r=list(csv.DictReader(open(sys.argv[1]))); print(" ".join(x[sys.argv[2]] for x in r))' "$1" "$2"; }
# wait_until SECONDS COMMAND...: polls every 0.2 s until COMMAND succeeds; false on timeout.
wait_until() { local end=$((SECONDS + $1)); shift; until "$@"; do [ $SECONDS -ge $end ] && return 1; sleep 0.2; done; }

# 1. The same sweep here (one after another, then two at a time) and through Slurm.
values="$offset=3,2,0,1.5"
t=$SECONDS; "$upanel" sweep "$case_file" --set "$values" --out serial -j 1 >serial.out 2>&1; serial_s=$((SECONDS - t))
t=$SECONDS; expect 1 "local sweep, one member failing" -- "$upanel" sweep "$case_file" --set "$values" --out local -j 2; local_s=$((SECONDS - t))
t=$SECONDS
expect 1 "Slurm sweep, one member failing (--wait)" -- "$upanel" sweep "$case_file" --set "$values" --out slurm --engine slurm --cpus-per-task 1 --wait
slurm_s=$((SECONDS - t))
contains "Slurm sweep" "submitted pass: job array"
contains "Slurm sweep" "every member has ended"
contains "Slurm sweep" "3 of 4 members completed"
echo "wall time of the 4-member sweep: serial ${serial_s} s, local -j 2 ${local_s} s, local Slurm ${slurm_s} s"
if [ -f slurm/sweep.csv ] && diff <(without_timing local/sweep.csv) <(without_timing slurm/sweep.csv) >sweep.diff; then
  ok "sweep.csv through Slurm equals the local one (apart from wall_s)"
else bad "sweep.csv differs between the engines"; head -20 sweep.diff; fi
if [ "$(column slurm/sweep.csv state)" = "completed completed collision completed" ]; then ok "states: the failing member is reported, the others completed"
else bad "states: $(column slurm/sweep.csv state)"; fi
if grep -q "overlap at t = 0.16 s (step 8)" slurm/sweep.csv; then ok "the failing member's error is in sweep.csv"; else bad "no error in sweep.csv"; fi
if [ -s slurm/comparison.html ] && ls slurm/slurm/gather_*.out >/dev/null 2>&1; then ok "the gather job wrote the comparison report"; else bad "no comparison report from the gather job"; fi
if grep -q '^#SBATCH --array=0,1,2,3$' slurm/slurm/array.sbatch && grep -q -- '--cpus-per-task=1' slurm/slurm/array.sbatch; then
  ok "one job array of the 4 members"; else bad "array.sbatch"; cat slurm/slurm/array.sbatch; fi

# 2. The dry run prints the scripts and submits nothing.
jobs_before="$(scontrol -o show job 2>/dev/null | grep -c JobId)"
expect 0 "Slurm dry run" -- "$upanel" sweep "$case_file" --set "$values" --out dry --engine slurm --partition debug --time 00:10:00 --mem 1G --dry-run
contains "Slurm dry run" "#SBATCH --array=0,1,2,3"
contains "Slurm dry run" "#SBATCH --partition=debug"
contains "Slurm dry run" "#SBATCH --time=00:10:00"
contains "Slurm dry run" "--dependency=afterany:ARRAY_JOB_ID"
if [ ! -e dry ] && [ "$(scontrol -o show job 2>/dev/null | grep -c JobId)" = "$jobs_before" ]; then ok "the dry run wrote and submitted nothing"; else bad "the dry run left something"; fi

# 3. Cancelled mid-run: the long member (300 steps of 1056 panels, about 5 s) is cancelled after
#    20 of its steps; the command returned at once with the job ids.
slow=(--set "bodies.0.motion.velocity=[0.5,0,0]" --set bodies.1.geometry.axial_panels=24 --set bodies.1.geometry.azimuthal_panels=40)
expect 0 "Slurm sweep without --wait" -- "$upanel" sweep "$case_file" --set "$offset=3,2.5,2,1.5" --set time.steps=8,8,8,300 --zip \
  --set output.snapshot_every=5 "${slow[@]}" --out cancel --engine slurm --cpus-per-task 1
array="$(sed -n 's/.*job array \([0-9]*\) .*/\1/p' <<<"$out")"
if [ -n "$array" ]; then ok "job array $array submitted"; else bad "no job array id in: $out"; fi
long="cancel/position.1=1.5,steps=300"
rows() { echo $(($(cat "$long/loads.csv" 2>/dev/null | wc -l) - 1)); }
started() { [ "$(rows)" -ge 20 ]; }
if wait_until 120 started; then ok "the long member is running ($(rows) steps)"; else bad "the long member did not start"; fi
scancel "${array}_3"
if wait_until 120 test -f cancel/sweep.csv; then ok "the gather job ran after the cancellation"; else bad "no sweep.csv after the cancellation"; fi
wait_until 30 test -z "$(squeue -h)"
if [ "$(column cancel/sweep.csv state)" = "completed completed completed cancelled" ]; then ok "the cancelled member is reported as cancelled"
else bad "states after scancel: $(column cancel/sweep.csv state)"; fi
n="$(rows)"; if [ "$n" -lt 300 ]; then ok "it stopped after $n of 300 steps"; else bad "it ran to the end"; fi

# 4. --resume submits only the cancelled member; it continues from its last snapshot.
expect 0 "resume through Slurm" -- "$upanel" sweep --resume cancel --wait
contains "resume through Slurm" "1 of 4 member(s) to run"
contains "resume through Slurm" "position.1=1.5,steps=300 (interrupted, continues from its last snapshot)"
contains "resume through Slurm" "4 of 4 members completed"
if grep -q '^#SBATCH --array=3$' cancel/slurm/array.sbatch; then ok "the resubmitted array holds member 3 alone"; else bad "resubmitted array: $(grep array= cancel/slurm/array.sbatch)"; fi
if grep -q "resuming from its last snapshot" "$long.log"; then ok "the member's log says it resumed"; else bad "no resume in the member's log"; fi
for m in 0 1 2; do
  n="$(cat cancel/*.log | grep -c "== upanel sweep: member $m ")"
  if [ "$n" = 1 ]; then ok "member $m ran once"; else bad "member $m ran $n times"; fi
done
"$upanel" run "$case_file" --set "$offset=1.5" --set time.steps=300 --set output.snapshot_every=5 "${slow[@]}" --out straight -q >/dev/null 2>&1
if cmp -s straight/loads.csv "$long/loads.csv"; then ok "the resumed member's loads.csv equals an uninterrupted run's"; else bad "the resumed member's loads differ"; fi
if [ "$(column cancel/sweep.csv state)" = "completed completed completed completed" ]; then ok "after the resume every member completed"; else bad "states after resume: $(column cancel/sweep.csv state)"; fi

# 5. Preempted: Slurm requeues a running task (scontrol requeue, as preemption with
#    PreemptMode=REQUEUE does); when it starts again it continues from its last snapshot, and
#    the gather job waits for it.
expect 0 "Slurm sweep to preempt" -- "$upanel" sweep "$case_file" --set "$offset=3,1.5" --set time.steps=8,300 --zip \
  --set output.snapshot_every=5 "${slow[@]}" --out preempt --engine slurm --cpus-per-task 1
array="$(sed -n 's/.*job array \([0-9]*\) .*/\1/p' <<<"$out")"
long="preempt/position.1=1.5,steps=300"
if wait_until 120 started; then ok "the long member is running ($(rows) steps)"; else bad "the long member did not start"; fi
if scontrol requeue "${array}_1"; then ok "task ${array}_1 requeued after $(rows) steps"; else bad "scontrol requeue failed"; fi
if wait_until 180 test -f preempt/sweep.csv; then ok "the gather job ran after the requeued task"; else bad "no sweep.csv after the requeue"; fi
if [ "$(column preempt/sweep.csv state)" = "completed completed" ]; then ok "the preempted member completed"; else bad "states after requeue: $(column preempt/sweep.csv state)"; fi
if grep -q "resuming from its last snapshot" "$long.log"; then ok "the requeued task resumed from its last snapshot"; else bad "the requeued task did not resume"; tail -5 "$long.log"; fi
if cmp -s straight/loads.csv "$long/loads.csv"; then ok "the preempted member's loads.csv equals an uninterrupted run's"; else bad "the preempted member's loads differ"; fi

# 6. The fixture stops every daemon it started.
slurm_stop; trap - EXIT
if pgrep -f -- "$work/cluster" >/dev/null; then bad "processes of the test cluster are left"; pgrep -af -- "$work/cluster"; else ok "no process of the test cluster is left"; fi

echo "sweep_slurm: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
