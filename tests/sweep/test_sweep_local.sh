#!/usr/bin/env bash
# `mcmotion-spt sweep --jobs` on this machine (docs/sweeps.md): a case that fails does not stop the others
# and is the only one run again; a stopped sweep leaves its running cases missing and no .tmp; merge is
# repeatable; the figures are drawn; a case run again starts from its solved knee-torque neighbour.
# Usage: test_sweep_local.sh path/to/mcmotion-spt scratch-folder
set -u
exe="$1"
work="$2"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
cat > small.json <<'JSON'
{"overrides": {"solver": {"max_iterations": 3}}, "scenarios": ["Sc5"],
 "axes": {"knee_torque": [20, 30], "subject.mass": [70, 80]}}
JSON

# 1. A case whose folder cannot be made fails alone.
mkdir -p out/cases && : > out/cases/knee_torque-20__mass-80
"$exe" sweep small.json -o out --jobs 2 --threads 1 > run1.txt 2>&1
rc=$?
cat run1.txt
[ "$rc" -eq 1 ] || fail "exit $rc, expected 1"
grep -q "knee_torque-20__mass-80: outputs not written" run1.txt || fail "the failed case is not reported"
grep -q "merged: 4 cases (3 complete, 1 missing, 0 failed)" run1.txt || fail "not 3 complete and 1 missing"
grep -q "knee_torque-20__mass-80" out/logs/knee_torque-20__mass-80.log || fail "no error in the case's log"
[ -s out/figures/sweep_peak_forces.png ] && [ -s out/figures/sweep_heatmap_Sc5.png ] || fail "figures missing"
md5sum out/cases/*/case.json out/cases/*/study_summary.json > before.md5

# 2. Running the sweep again runs the missing case only.
rm out/cases/knee_torque-20__mass-80
"$exe" sweep small.json -o out --jobs 2 --threads 1 --no-figures > run2.txt 2>&1
cat run2.txt
grep -q "4 cases, 3 complete, 1 to run" run2.txt || fail "not 1 case to run"
grep -q "merged: 4 cases (4 complete, 0 missing, 0 failed)" run2.txt || fail "not 4 complete"
md5sum -c --quiet before.md5 || fail "a complete case ran again"
[ "$(grep -c '^\[' run2.txt)" -eq 1 ] || fail "more than one case ran"

# 3. merge again: the same summary, byte for byte.
cp out/sweep_summary.json first.json
"$exe" merge out --no-figures > merge.txt 2>&1 || fail "merge: $(cat merge.txt)"
cmp -s first.json out/sweep_summary.json || fail "merge changed the summary"
/usr/bin/python3 - <<'PY' || fail "summary content"
import csv, json
s = json.load(open("out/sweep_summary.json"))
assert [e["name"] for e in s["cases"]] == ["knee_torque-20__mass-70", "knee_torque-20__mass-80",
                                          "knee_torque-30__mass-70", "knee_torque-30__mass-80"], s["cases"]
for e in s["cases"]:
    assert e["scenario"] == "Sc5" and e["iterations"] == 3 and e["success"] is False, e
    assert e["knee_torque"] == e["values"]["knee_torque"], e
    assert abs(e["body_weight"] - e["values"]["subject.mass"] * 9.81) < 1e-9, e
rows = list(csv.DictReader(open("out/sweep_summary.csv")))
assert len(rows) == 4 and rows[3]["values.subject.mass"] == "80", rows[3]
assert abs(float(rows[3]["peak_force_leading_hand"]) - s["cases"][3]["peak_force_leading_hand"]) < 1e-6
print("summary: 4 entries, CSV = JSON")
PY

# 4. SIGTERM to a running sweep (a long solve): exit 130 within seconds, the stopped case without a record
# (missing: it runs with the next sweep), no .tmp, no case process left.
cat > long.json <<'JSON'
{"overrides": {"solver": {"max_iterations": 500}}, "scenarios": ["Sc5"], "axes": {"knee_torque": [25]}}
JSON
"$exe" sweep long.json -o long --jobs 1 --threads 1 --no-figures > run3.txt 2>&1 &
sweep=$!
for _ in $(seq 300); do grep -q "iter     0" long/logs/knee_torque-25.log 2>/dev/null && break; sleep 0.1; done
grep -q "iter     0" long/logs/knee_torque-25.log || fail "the long case did not start: $(cat run3.txt)"
kill -TERM "$sweep"
stopped=$(date +%s)
wait "$sweep"
rc=$?
cat run3.txt
[ "$rc" -eq 130 ] || fail "stopped sweep: exit $rc, expected 130"
[ $(( $(date +%s) - stopped )) -lt 60 ] || fail "the sweep took more than 60 s to stop"
grep -q "stopped by a signal" long/logs/knee_torque-25.log || fail "the case did not stop itself: $(tail -3 long/logs/knee_torque-25.log)"
[ ! -e long/cases/knee_torque-25/case.json ] || fail "a stopped case has a record"
# (from /proc: procps, and so pgrep, is not on every machine)
for cmdline in /proc/[0-9]*/cmdline; do
  tr '\0' ' ' < "$cmdline" 2>/dev/null | grep -q "sweep long/sweep.json -o long --case" && fail "a case process outlived the sweep"
done
[ -z "$(find . -name '*.tmp')" ] || fail "stray .tmp files: $(find . -name '*.tmp')"
"$exe" sweep long.json -o long --dry-run > plan_long.txt 2>&1
grep -q "knee_torque-25 .*to run" plan_long.txt || fail "the stopped case is not to run: $(cat plan_long.txt)"

# 4b. kill -9 of the runner (issue 32 item 7): its case process gets SIGTERM from the kernel (parent-death
# signal) and ends without a record; a case still running under another process (its lock held) is not
# counted as failed by a resumed sweep.
"$exe" sweep long.json -o killed --jobs 1 --threads 1 --no-figures > run4.txt 2>&1 &
sweep=$!
for _ in $(seq 300); do grep -q "iter     0" killed/logs/knee_torque-25.log 2>/dev/null && break; sleep 0.1; done
grep -q "iter     0" killed/logs/knee_torque-25.log || fail "the killed sweep's case did not start: $(cat run4.txt)"
kill -9 "$sweep"
wait "$sweep" 2>/dev/null
left=1
for _ in $(seq 100); do
  left=0
  for cmdline in /proc/[0-9]*/cmdline; do
    tr '\0' ' ' < "$cmdline" 2>/dev/null | grep -q "sweep killed/sweep.json -o killed --case" && left=1
  done
  [ "$left" -eq 0 ] && break
  sleep 0.1
done
[ "$left" -eq 0 ] || fail "a case process outlived the killed sweep runner"
[ ! -e killed/cases/knee_torque-25/case.json ] || fail "the case of a killed runner has a record"
flock killed/cases/knee_torque-25/.lock sleep 30 &
holder=$!
sleep 0.3
"$exe" sweep long.json -o killed --jobs 1 --threads 1 --no-figures > run5.txt 2>&1
rc=$?
kill "$holder" 2>/dev/null
wait "$holder" 2>/dev/null
cat run5.txt
grep -q "knee_torque-25: running in another process .* 0 failed, 1 elsewhere" run5.txt ||
  fail "a case running elsewhere is counted as failed: $(cat run5.txt)"
grep -q "merged: 1 cases (0 complete, 1 missing, 0 failed)" run5.txt || fail "merge of a running case: $(cat run5.txt)"
grep -q '"status": "running in another process"' killed/sweep_summary.json || fail "the summary does not say running"
[ "$rc" -eq 1 ] || fail "resumed sweep with a case elsewhere: exit $rc, expected 1"

# 5. Warm starts: with a stall rule that accepts after a few iterations, case 35 N·m run again starts
# from the solved 30 N·m case (its first iterate is not the initial guess).
cat > warm.json <<'JSON'
{"overrides": {"solver": {"max_iterations": 6, "stall_iterations": 2, "stall_relative_change": 10,
                          "stall_violation": 1e9, "acceptable_violation": 1e9}},
 "scenarios": ["Sc5"], "axes": {"knee_torque": [30, 35]}}
JSON
"$exe" sweep warm.json -o warm --jobs 2 --threads 1 --no-figures > warm1.txt 2>&1 || fail "warm sweep: $(cat warm1.txt)"
guess_cost=$(sed -n 's/.*iter     0  cost *\([0-9.]*\).*/\1/p' warm/logs/knee_torque-35.log)
rm -rf warm/cases/knee_torque-35
"$exe" sweep warm.json -o warm --jobs 2 --threads 1 --no-figures --dry-run > plan.txt 2>&1
grep -q "knee_torque-35 .*to run, warm start from knee_torque-30" plan.txt || fail "no warm start planned: $(cat plan.txt)"
"$exe" sweep warm.json -o warm --jobs 2 --threads 1 --no-figures > warm2.txt 2>&1 || fail "warm re-run: $(cat warm2.txt)"
warm_cost=$(sed -n 's/.*iter     0  cost *\([0-9.]*\).*/\1/p' warm/logs/knee_torque-35.log)
grep -q '"warm_start_from": "knee_torque-30"' warm/cases/knee_torque-35/case.json || fail "record: no warm start"
grep -q '"warm_start_from": "warm/cases/knee_torque-30/Sc5_solution.json"' warm/sweep_summary.json ||
  fail "summary: the solve did not start from case 30's solution"
[ -n "$guess_cost" ] && [ -n "$warm_cost" ] && [ "$guess_cost" != "$warm_cost" ] ||
  fail "the first iterate is the guess's (cost $guess_cost vs $warm_cost)"
echo "warm start: first cost $warm_cost (from the guess: $guess_cost)"

# 6. --chain: one pass, each subject group by decreasing knee torque, each case from the one before.
cat > chain.json <<'JSON'
{"overrides": {"solver": {"max_iterations": 6, "stall_iterations": 2, "stall_relative_change": 10,
                          "stall_violation": 1e9, "acceptable_violation": 1e9}},
 "scenarios": ["Sc5"], "axes": {"subject.mass": [70, 80], "knee_torque": [30, 35, 40]}}
JSON
"$exe" sweep chain.json -o chain --chain --dry-run > chain_plan.txt 2>&1
grep -q "mass-70__knee_torque-35 .*warm start from mass-70__knee_torque-40 (after it runs" chain_plan.txt &&
  grep -q "mass-80__knee_torque-30 .*warm start from mass-80__knee_torque-35 (after it runs" chain_plan.txt ||
  fail "chain plan: $(cat chain_plan.txt)"
"$exe" sweep chain.json -o chain --chain --jobs 2 --threads 1 --no-figures > chain.txt 2>&1 || fail "chain: $(cat chain.txt)"
cat chain.txt
for m in 70 80; do
  grep -q '"warm_start_from": null' "chain/cases/mass-${m}__knee_torque-40/case.json" &&
    grep -q "\"warm_start_from\": \"mass-${m}__knee_torque-40\"" "chain/cases/mass-${m}__knee_torque-35/case.json" &&
    grep -q "\"warm_start_from\": \"mass-${m}__knee_torque-35\"" "chain/cases/mass-${m}__knee_torque-30/case.json" ||
    fail "chain records of mass $m"
done
# each case started after its source ended
/usr/bin/python3 - <<'PY' || fail "a chained case started before its source ended"
import json
for m in (70, 80):
    r = [json.load(open(f"chain/cases/mass-{m}__knee_torque-{t}/case.json")) for t in (40, 35, 30)]
    assert r[0]["finished"] <= r[1]["started"] and r[1]["finished"] <= r[2]["started"], r
print("chain: 40 -> 35 -> 30 N·m in order for each mass")
PY
[ -z "$(find . -name '*.tmp')" ] || fail "stray .tmp files: $(find . -name '*.tmp')"
echo "PASS"
