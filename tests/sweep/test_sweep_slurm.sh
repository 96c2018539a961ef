#!/usr/bin/env bash
# `mcmotion-spt sweep --slurm` against a real single-node Slurm (slurm_single_node.sh): a 4-case sweep with
# a small iteration budget goes out as a job array plus a merge job; their merged summary must equal a local
# `--jobs 2` run of the same sweep (statuses and numbers; one thread per solve in both). Then one task's
# output is removed and the sweep submitted again: only that case runs, the others' records stay as they
# were, and the summary is the same again. The daemons are stopped by pid at the end, also on failure.
# Exit 77 (skipped) when no Slurm can be started here (not root, packages missing).
# Usage: test_sweep_slurm.sh path/to/mcmotion-spt scratch-folder
set -u
exe="$1"
work="$2"
here="$(cd "$(dirname "$0")" && pwd)"
slurm="$here/slurm_single_node.sh"
bash "$slurm" stop "$work/slurm_daemons" 2>/dev/null
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
trap 'bash "$slurm" stop "$work/slurm_daemons"' EXIT
out=$(bash "$slurm" start "$work/slurm_daemons")
rc=$?
[ "$rc" -eq 77 ] && { echo "$out"; exit 77; }
[ "$rc" -eq 0 ] || { echo "FAIL: Slurm did not start: $out"; exit 1; }
export SLURM_CONF="$work/slurm_daemons/slurm.conf"
export PATH="$PATH:/usr/sbin"
fail() { echo "FAIL: $*"; exit 1; }

cat > sweep.json <<'EOF'
{"comment": "4 cases, 3 Ipopt iterations each: the orchestration, not the optimum",
 "overrides": {"solver": {"max_iterations": 3}},
 "scenarios": ["Sc5"],
 "axes": {"knee_torque": [20, 30], "subject.mass": [70, 80]}}
EOF

# Waits until the jobs with these ids have left the queue (accounting is off: squeue is the record).
wait_jobs() {
  for _ in $(seq 600); do
    [ -z "$(squeue -h -j "$1" 2>/dev/null)" ] && return 0
    sleep 0.5
  done
  squeue
  return 1
}
submit() {
  "$exe" sweep sweep.json -o "$1" --slurm --threads 1 --max-parallel 2 --time 00:10:00 --job-name mcmotion-test \
    > submit.txt 2>&1 || fail "submission: $(cat submit.txt)"
  cat submit.txt
  grep -q "submitted: array job [0-9]* ($2 tasks), merge job [0-9]*" submit.txt || fail "no job ids for $2 tasks"
  ids=$(sed -n 's/.*array job \([0-9]*\) .*merge job \([0-9]*\) .*/\1,\2/p' submit.txt)
  wait_jobs "$ids" || fail "jobs $ids did not finish in 300 s"
}

# The same sweep on this machine, two at a time.
"$exe" sweep sweep.json -o local --jobs 2 --threads 1 --no-figures > local.txt 2>&1
rc=$?
[ "$rc" -eq 1 ] || fail "local sweep: exit $rc, expected 1 (3 iterations accept nothing): $(cat local.txt)"

submit on_slurm 4
grep -q "merged: 4 cases (4 complete, 0 missing, 0 failed)" on_slurm/logs/slurm-*-merge.out ||
  fail "merge job: $(cat on_slurm/logs/slurm-*-merge.out)"
[ -s on_slurm/figures/sweep_peak_forces.png ] || fail "the merge job drew no figure"
[ "$(ls on_slurm/logs/slurm-*_*.out | wc -l)" -eq 4 ] || fail "not 4 task logs: $(ls on_slurm/logs)"

# Same statuses and numbers; only the wall-clock times differ.
same_summary() {
  /usr/bin/python3 - "$1" "$2" <<'EOF'
import json, sys
def load(folder):
    s = json.load(open(f"{folder}/sweep_summary.json"))
    for e in s["cases"]:
        e.pop("solve_time")
        e["warm_start_from"] = e["warm_start_from"].split("/cases/")[-1]  # the folders differ
    return s
a, b = load(sys.argv[1]), load(sys.argv[2])
if a != b:
    for x, y in zip(a["cases"], b["cases"]):
        if x != y:
            print("differ:", json.dumps(x), "\n   vs:", json.dumps(y))
    sys.exit(1)
n = a["counts"]
assert n["cases"] == n["complete"] == n["entries"] == 4, n
for e in a["cases"]:
    assert e["iterations"] > 0 and e["peak_force_leading_hand"] > 0, e
print(f"summaries equal: {len(a['cases'])} entries, e.g. {a['cases'][0]['name']}: "
      f"peak leading hand {a['cases'][0]['peak_force_leading_hand']:.6f} N")
EOF
}
same_summary local on_slurm || fail "the Slurm summary differs from the local one"

# Remove one task's output: only that case runs again.
victim=knee_torque-30__mass-70
for c in on_slurm/cases/*/; do
  n=$(basename "$c")
  [ "$n" = "$victim" ] || md5sum "$c/case.json" "$c/study_summary.json" >> before.md5
done
rm -rf "on_slurm/cases/$victim"
submit on_slurm 1
grep -q "4 cases, 3 complete, 1 to run" submit.txt || fail "not 1 case to run: $(cat submit.txt)"
md5sum -c --quiet before.md5 || fail "a complete case ran again"
[ -s "on_slurm/cases/$victim/case.json" ] || fail "$victim did not run again"
grep -qF "CASES=('2')" on_slurm/slurm/sweep_array.sh || fail "the array is not case 2 alone: $(cat on_slurm/slurm/sweep_array.sh)"
same_summary local on_slurm || fail "the summary after the re-run differs"

# --chain: one array task per subject group, its cases by decreasing knee torque, each warm-started from the
# one before (a stall rule accepts after 2 iterations); equal to the local --chain run.
cat > chain.json <<'JSON'
{"overrides": {"solver": {"max_iterations": 6, "stall_iterations": 2, "stall_relative_change": 10,
                          "stall_violation": 1e9, "acceptable_violation": 1e9}},
 "scenarios": ["Sc5"], "axes": {"subject.mass": [70, 80], "knee_torque": [30, 40]}}
JSON
"$exe" sweep chain.json -o chain_local --chain --jobs 2 --threads 1 --no-figures > chain_local.txt 2>&1 ||
  fail "local chain: $(cat chain_local.txt)"
# The chain goes into a folder whose name has a '%' (sbatch would expand %A in --output) and a blank.
cs='chain 100%A_slurm'
"$exe" sweep chain.json -o "$cs" --chain --slurm --threads 1 --time 00:10:00 > submit.txt 2>&1 || fail "$(cat submit.txt)"
cat submit.txt
grep -q "submitted: array job [0-9]* (2 tasks)" submit.txt || fail "not one task per chain"
ids=$(sed -n 's/.*array job \([0-9]*\) .*merge job \([0-9]*\) .*/\1,\2/p' submit.txt)
wait_jobs "$ids" || fail "chain jobs $ids did not finish"
[ "$(ls "$cs"/logs/slurm-*_*.out | wc -l)" -eq 2 ] || fail "the task logs are not in '$cs/logs': $(ls -R . | head -40)"
grep -q '"warm_start_from": "mass-80__knee_torque-40"' "$cs/cases/mass-80__knee_torque-30/case.json" ||
  fail "the Slurm chain did not warm-start"
same_summary chain_local "$cs" || fail "the Slurm chain summary differs from the local one"
[ -z "$(find . -name '*.tmp')" ] || fail "stray .tmp files: $(find . -name '*.tmp')"
echo "PASS"
