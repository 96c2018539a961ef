#!/usr/bin/env bash
# Hostile input to `mcmotion-spt sweep` and `merge` (docs/sweeps.md): every case exits 2 with a message
# naming the file, key or option and the reason, and writes nothing (the sweep folder is not created) and
# submits nothing. Usage: sweep_hostile.sh path/to/mcmotion-spt scratch-folder
source "$(cd "$(dirname "$0")" && pwd)/../cli/expect_bad.sh" "$1" "$2"
expect_bad() { expect_bad_run "$1" "$exe" sweep "${@:2}" -o out; }
put() { printf '%s' "$2" > "$1"; }

put good.json '{"overrides": {"solver": {"max_iterations": 2}}, "scenarios": ["Sc5"], "axes": {"knee_torque": [20, 30]}}'
expect_bad "sweep: cannot open 'missing.json'" missing.json
mkdir -p folder.json
expect_bad "sweep: 'folder.json' is a folder" folder.json
put truncated.json '{"axes": {"subject.mass": [70,'
expect_bad "sweep 'truncated.json': not valid JSON" truncated.json
printf '{"comment": "\xff\xfe"}' > bytes.json
expect_bad "sweep 'bytes.json': not valid JSON" bytes.json
put dup.json '{"axes": {}, "axes": {}}'
expect_bad "duplicate key 'axes'" dup.json
put path.json '{"axes": {"subject.mas": [70, 80]}}'
expect_bad "sweep 'path.json': axes.subject.mas: unknown key path" path.json
put empty.json '{"axes": {"subject.mass": []}}'
expect_bad "axes.subject.mass is empty" empty.json
put step0.json '{"axes": {"subject.mass": {"from": 60, "to": 80, "step": 0}}}'
expect_bad "axes.subject.mass.step is 0" step0.json
put sign.json '{"axes": {"subject.mass": {"from": 80, "to": 60, "step": 5}}}'
expect_bad "has the wrong sign to go from 80 to 60" sign.json
put names.json '{"axes": {"solver.ipopt_options.linear_solver": ["ma 27", "ma_27"]}}'
expect_bad "duplicate case name 'linear_solver-ma_27'" names.json
put many.json '{"axes": {"subject.mass": {"from": 60, "to": 80, "step": 1}}}'
expect_bad "21 cases, more than --max-cases 20: pass --yes" many.json --max-cases 20
put mass.json '{"axes": {"subject.mass": [70, -5]}}'
expect_bad "case 1 (subject.mass = -5): subject.mass/height" mass.json
put big.json '{"axes": {"subject.mass": [1e308]}}'
expect_bad "subject.mass = 1e+308" big.json
put frac.json '{"axes": {"spline.control_points": [11.5]}}'
expect_bad "spline.control_points: must be an integer, not 11.5" frac.json
put ipopt.json '{"scenarios": ["Sc5"], "axes": {"solver.ipopt_options.mu_strategy": ["adaptive", "sideways"]}}'
expect_bad "case 1 mu_strategy-sideways: solver:" ipopt.json
put effort.json '{"overrides": {"subject": {"effort_override": {"no_such_joint": 10}}}}'
expect_bad "no_such_joint" effort.json
put knee.json '{"axes": {"knee_torque": [10, 20]}}'
expect_bad "run exactly one of them (now 6)" knee.json
put scen.json '{"scenarios": ["Sc8"]}'
expect_bad "scenarios[0]: no scenario 'Sc8'" scen.json
put base.json '{"base": "../nowhere/cfg.json"}'
expect_bad "base: spt config: cannot open" base.json
rm -rf out
PATH="$work/no_bin" "$exe" sweep good.json -o out --slurm > stdout.txt 2> stderr.txt
rc=$?
if [ "$rc" -eq 2 ] && grep -qF "no 'sbatch' on the PATH" stderr.txt && [ ! -e out ]; then
  echo "ok: --slurm without sbatch -> $(cat stderr.txt)"
else
  echo "FAIL: --slurm without sbatch: exit $rc: $(cat stderr.txt)"; failures=$((failures + 1))
fi
put hm.json '{"axes": {"subject.mass": [70, 80]}}'
expect_bad "--heatmap 'subject.mass,friction.hands': 'friction.hands' is not an axis" hm.json --heatmap subject.mass,friction.hands
expect_bad "--case 2: the sweep has 2 cases (0..1)" good.json --case 2
expect_bad "--warm-from: no case 'knee_torque-99'" good.json --case 0 --warm-from knee_torque-99
expect_bad "--warm-from and --warm-from-case go with --case" good.json --warm-from knee_torque-20
expect_bad "--case runs one case here: not with --slurm" good.json --case 0 --slurm
expect_bad "--jobs must be in 1..256" good.json --jobs 0
expect_bad "--threads must be in 1..256" good.json --threads 1000
expect_bad "--case -1: the sweep has 2 cases (0..1)" good.json --case -1
mkdir -p fakebin && printf '#!/bin/sh\necho "fake sbatch ran" >&2; exit 1\n' > fakebin/sbatch && chmod +x fakebin/sbatch
# Issue 32: hostile keys in each open map, as axis keys and in the overrides: refused (exit 2) before
# anything is written or run; none reaches a case name, a folder, the CSV or a script.
rm -f /tmp/mcmotion_sweep_pwned
for map in constraints.term_focus_margin constraints.term_truncation_tolerance solver.ipopt_options \
    subject.effort_override; do
  for key in '$(touch${IFS}/tmp/mcmotion_sweep_pwned)' 'a/b' 'x,"y' 'contact_placment_band'; do
    f="hostile_$RANDOM.json"
    /usr/bin/python3 -c 'import json, sys; print(json.dumps({"scenarios": ["Sc5"], "axes": {sys.argv[1] + "." + sys.argv[2]: [0.5, 1]}}))' "$map" "$key" > "$f"
    # a name of the right form but unknown: named by the model's or Ipopt's own check
    safe=no
    [ "$key" = contact_placment_band ] && [ "${map%%.*}" != constraints ] && safe=yes
    case "$map:$safe" in
      constraints.*) expect_bad "$map: no constraint term called" "$f" ;;
      *:yes) expect_bad "'contact_placment_band'" "$f" ;;
      solver.*) expect_bad "solver.ipopt_options: '" "$f" ;;
      *) expect_bad "subject.effort_override" "$f" ;;
    esac
    /usr/bin/python3 -c 'import json, sys; m, k = sys.argv[1].split("."); print(json.dumps({"scenarios": ["Sc5"], "overrides": {m: {k: {sys.argv[2]: 1}}}}))' "$map" "$key" > "$f"
    if [ "$safe" = yes ]; then expect_bad "'contact_placment_band'" "$f"; else expect_bad "overrides:" "$f"; fi
  done
done
[ ! -e /tmp/mcmotion_sweep_pwned ] || { echo "FAIL: a sweep key ran a command"; failures=$((failures + 1)); }
# The typo of issue 32 item 3, in a configuration file as the base.
put typo_cfg.json '{"constraints": {"term_focus_margin": {"contact_placment_band": 0.01}}}'
put typo.json '{"base": "typo_cfg.json"}'
expect_bad "term_focus_margin: no constraint term called 'contact_placment_band'" typo.json
# Ranges that wrap or overflow 64-bit integers.
put wrap.json '{"scenarios": ["Sc5"], "axes": {"knee_torque": {"from": 18446744073709551615, "to": 0, "step": -1}}}'
expect_bad "outside the 64-bit integer range" wrap.json
put overflow.json '{"scenarios": ["Sc5"], "axes": {"subject.mass": {"from": 0, "to": 1.8e19, "step": 9000000000000000000}}}'
expect_bad "leaves the 64-bit integer range" overflow.json
# Values that mean the same, and axes that overlap.
put zero.json '{"scenarios": ["Sc5"], "axes": {"knee_torque": [0, -0.0]}}'
expect_bad "lists 0 and -0.0, which mean the same" zero.json
put one.json '{"scenarios": ["Sc5"], "axes": {"subject.mass": [70, 70.0]}}'
expect_bad "which mean the same" one.json
put overlap.json '{"axes": {"subject": [{"mass": 70}], "subject.mass": [80]}}'
expect_bad "axes.subject and axes.subject.mass overlap" overlap.json
put overlap2.json '{"axes": {"contacts.left_hand.position": [[0.5, 0.3, 0.4]], "contacts.left_hand.position.2": [0.5]}}'
expect_bad "axes.contacts.left_hand.position and axes.contacts.left_hand.position.2 overlap" overlap2.json
# Readers: only regular files of bounded size; a NUL in a path.
mkfifo fifo.json
put fifo_base.json '{"base": "fifo.json"}'
expect_bad "is not a regular file" fifo_base.json
expect_bad "sweep: '/dev/zero' is not a regular file" /dev/zero
put zero_base.json '{"base": "/dev/zero"}'
expect_bad "'/dev/zero' is not a regular file" zero_base.json
put nul_base.json '{"base": "good.json\u0000.json"}'
expect_bad "embedded NUL byte" nul_base.json
# A backslash in the sweep folder cannot go into sbatch's --output patterns.
PATH="$work/fakebin:$PATH" expect_bad_run "has a backslash" "$exe" sweep good.json -o 'out\x' --slurm
[ ! -e 'out\x' ] || { echo "FAIL: the backslash folder was made"; failures=$((failures + 1)); }
# The Slurm options are checked after sbatch is found: a fake one that must never run.
PATH="$work/fakebin:$PATH" expect_bad "--sbatch-arg 'account' is not an sbatch option" good.json --slurm --sbatch-arg account
PATH="$work/fakebin:$PATH" expect_bad "--partition 'a b' has a blank" good.json --slurm --partition "a b"
PATH="$work/fakebin:$PATH" expect_bad "--max-parallel must be >= 0" good.json --slurm --max-parallel -1
put file_out ''
"$exe" sweep good.json -o file_out > stdout.txt 2> stderr.txt
rc=$?
if [ "$rc" -eq 2 ] && grep -qF "output 'file_out' exists and is not a folder" stderr.txt; then
  echo "ok: output is a file"
else
  echo "FAIL: output is a file: exit $rc: $(cat stderr.txt)"; failures=$((failures + 1))
fi
# merge of a folder that is no sweep
mkdir -p not_a_sweep
"$exe" merge not_a_sweep > stdout.txt 2> stderr.txt
rc=$?
if [ "$rc" -eq 2 ] && grep -qF "'not_a_sweep' is not a sweep folder (no sweep.json)" stderr.txt && [ -z "$(ls not_a_sweep)" ]; then
  echo "ok: merge of a folder without sweep.json"
else
  echo "FAIL: merge not_a_sweep: exit $rc: $(cat stderr.txt)"; failures=$((failures + 1))
fi
# A sweep already running in the folder (its lock held): exit 2, nothing run.
mkdir -p busy
flock busy/.sweep.lock sleep 20 &
holder=$!
sleep 0.5
"$exe" sweep good.json -o busy > stdout.txt 2> stderr.txt
rc=$?
kill "$holder" 2>/dev/null
wait "$holder" 2>/dev/null
if [ "$rc" -eq 2 ] && grep -qF "another sweep is running in 'busy'" stderr.txt && [ ! -e busy/cases ]; then
  echo "ok: a second sweep in a busy folder"
else
  echo "FAIL: busy folder: exit $rc: $(cat stderr.txt)"; failures=$((failures + 1))
fi
# --dry-run lists and writes nothing.
rm -rf out
"$exe" sweep good.json -o out --dry-run > stdout.txt 2> stderr.txt
rc=$?
if [ "$rc" -eq 0 ] && grep -q "knee_torque-30 .*to run" stdout.txt && [ ! -e out ]; then
  echo "ok: --dry-run"
else
  echo "FAIL: --dry-run: exit $rc: $(cat stdout.txt stderr.txt)"; failures=$((failures + 1))
fi
echo "$failures failures"
[ "$failures" -eq 0 ]
