#!/usr/bin/env bash
# Hostile input to mcmotion-spt (issue 20): every case exits 2 with a message naming the file/key and the
# reason, and writes nothing (the output folder is not even created). Then a run whose outputs cannot be
# written: exit 3, the table printed, the scenario's own status kept, no stray .tmp file.
# Usage: spt_cli_hostile.sh path/to/mcmotion-spt scratch-folder
source "$(cd "$(dirname "$0")" && pwd)/expect_bad.sh" "$1" "$2"
expect_bad() { expect_bad_run "$1" "$exe" -q -o out "${@:2}"; }
cfg() { printf '%s' "$2" > "$1"; }

cfg escape.json '{"scenarios": [{"name": "../escaped_Sc1", "knee_torque": 10}]}'
expect_bad "scenarios[0].name '../escaped_Sc1'" -c escape.json
cfg subdir.json '{"scenarios": [{"name": "sub/dir/Sc1"}]}'
expect_bad "scenarios[0].name 'sub/dir/Sc1'" -c subdir.json
cfg hidden.json '{"scenarios": [{"name": ".hidden"}]}'
expect_bad "scenarios[0].name '.hidden'" -c hidden.json
cfg fraction.json '{"spline": {"degree": 5.9}}'
expect_bad "'fraction.json': spline.degree: must be an integer, not 5.9" -c fraction.json
cfg huge_int.json '{"spline": {"control_points": 4294967307}}'
expect_bad "spline.control_points: integer out of range: 4294967307" -c huge_int.json
cfg many_ctrl.json '{"spline": {"control_points": 100000}}'
expect_bad "spline.control_points must be in" -c many_ctrl.json
cfg trailing.json '{"subject": {"mass": 70}} {"subject": {"mass": -1}}'
expect_bad "'trailing.json': not valid JSON" -c trailing.json
cfg duplicate.json '{"subject": {"mass": 70, "mass": 80}}'
expect_bad "'duplicate.json': duplicate key 'subject.mass'" -c duplicate.json
cfg overflow.json '{"subject": {"mass": 1e999}}'
expect_bad "'overflow.json': not valid JSON: [json.exception.out_of_range.406] number overflow" -c overflow.json
cfg truncated.json '{"subject": {"mass": 7'
expect_bad "'truncated.json': not valid JSON" -c truncated.json
printf '{"scenarios": [{"name": "Sc\xff1"}]}' > utf8.json
expect_bad "'utf8.json': not valid JSON" -c utf8.json
cfg bool.json '{"subject": {"lock_head": 1}}'
expect_bad "subject.lock_head: must be true or false" -c bool.json
cfg tolerance.json '{"solver": {"tolerance": -1}}'
expect_bad "'tolerance.json': solver.tolerance and acceptable_tolerance must be positive" -c tolerance.json
cfg ipopt_range.json '{"solver": {"ipopt_options": {"tol": -3}}}'
expect_bad "'ipopt_range.json': solver: solve: Ipopt rejected option 'tol' = -3" -c ipopt_range.json
cfg ipopt_name.json '{"solver": {"ipopt_options": {"no_such_option": "x"}}}'
expect_bad "Ipopt rejected option 'no_such_option'" -c ipopt_name.json
cfg ma97.json '{"solver": {"ipopt_options": {"linear_solver": "ma97"}}}'
expect_bad "linear_solver 'ma97' is not available" -c ma97.json
cfg kkt.json '{"solver": {"kkt_solver": "pardiso"}}'
expect_bad "solver.kkt_solver must be \"mumps\" or \"condensed\", not \"pardiso\"" -c kkt.json
expect_bad "solver.kkt_solver must be \"mumps\" or \"condensed\", not \"ma57\"" --kkt-solver ma57
cfg epsilon.json '{"friction": {"unilateral_epsilon": -5}}'
expect_bad "'epsilon.json': motion problem: unilateral_epsilon" -c epsilon.json
cfg violation.json '{"solver": {"acceptable_violation": -1}}'
expect_bad "solver.acceptable_violation must be >= 0" -c violation.json
cfg mu.json '{"friction": {"hands": 1e308}}'
expect_bad "friction coefficients must be in (0, 100]" -c mu.json
cfg seat.json '{"contacts": {"seat_depth": 1e6}}'
expect_bad "seat_depth <= 2 m" -c seat.json
cfg position.json '{"contacts": {"left_hand": {"position": [1e300, 0, 0]}}}'
expect_bad "contacts.left_hand: position within 100 m" -c position.json
cfg effort.json '{"subject": {"effort_override": {"no_such_coordinate": 50}}}'
expect_bad "'effort.json': subject: human model: effort override: model: unknown joint or coordinate 'no_such_coordinate'" -c effort.json
cfg terms.json '{"constraints": {"interval_terms": ["bogus"]}}'
expect_bad "constraints.interval_terms: no constraint term called 'bogus'" -c terms.json
cfg threads.json '{"solver": {"threads": 100000}}'
expect_bad "solver.threads must be in 1..256" -c threads.json
cfg knee.json '{"scenarios": [{"name": "Sc2", "knee_torque": 1e300}]}'
expect_bad "scenarios[0] (Sc2).knee_torque must be finite" -c knee.json
cfg knee_type.json '{"scenarios": [{"name": "Sc2", "knee_torque": "ten"}]}'
expect_bad "scenarios[0].knee_torque: must be a number" -c knee_type.json
# The whole transfer's `phases` section (issue 36): phases out of order, a seat under the floor, durations
# that cannot hold the motion, a phase with no contacts; exit 2 with the key named, nothing written.
cfg order.json '{"phases": {"list": [{"name": "lift"}, {"name": "pre_lift"}, {"name": "post_lift"}]}}'
expect_bad "'order.json': phases.list[0].name: 'lift' out of order: phase 0 is 'pre_lift'" -c order.json --transfer tr
cfg floor.json '{"contacts": {"final_back": {"position": [-0.2, 0.2, -0.1], "yaw_deg": -35}}}'
expect_bad "'floor.json': contacts.final_back: the seat's height z = -0.100000 m is not above the floor" -c floor.json
cfg short_phase.json '{"phases": {"list": [{"name": "pre_lift", "duration": {"min": 0.01, "max": 0.02, "initial": 0.01}}, {"name": "lift"}, {"name": "post_lift"}]}}'
expect_bad "phases.list[0].duration: need 0.05 s <= min <= max <= 60 s (a phase shorter than 0.05 s cannot hold" -c short_phase.json
cfg total.json '{"phases": {"total_duration_max": 0.5}}'
expect_bad "phases.total_duration_max: 0.500000 s cannot hold the phases' shortest durations" -c total.json
cfg empty_phase.json '{"phases": {"list": [{"name": "pre_lift"}, {"name": "lift", "contacts": []}, {"name": "post_lift"}]}}'
expect_bad "phases.list[1].contacts: the phase 'lift' has no contacts" -c empty_phase.json
cfg seat_contact.json '{"phases": {"list": [{"name": "pre_lift"}, {"name": "lift", "contacts": ["right_foot", "initial_seat"]}, {"name": "post_lift"}]}}'
expect_bad "phases.list[1].contacts: 'initial_seat' is left at seat-off (pre_lift only)" -c seat_contact.json
cfg phase_key.json '{"phases": {"list": [{"name": "pre_lift", "knee": "fes"}, {"name": "lift"}, {"name": "post_lift"}]}}'
expect_bad "unknown key 'phases.list[0].knee'" -c phase_key.json
# Injury levels and objectives (issue 34): unknown joints, a refused passive set the contacts cannot carry,
# objective weights out of range; exit 2 with the key named, nothing written.
cfg joint.json '{"scenarios": [{"name": "X", "knee_torque": 10, "passive": ["ankels"]}]}'
expect_bad "'joint.json': scenarios[0].passive: no joint group or coordinate called 'ankels'" -c joint.json
cfg base_joint.json '{"scenarios": [{"name": "X", "passive": ["pelvis_tz"]}]}'
expect_bad "scenarios[0].passive: 'pelvis_tz' is a floating-base coordinate" -c base_joint.json
cfg twice.json '{"scenarios": [{"name": "X", "knee_torque": 10, "passive": ["knees"]}]}'
expect_bad "scenarios[0].passive: 'l_knee' is named twice" -c twice.json
cfg moments.json '{"injury": {"passive_moments": ["l_ankle_rotation"]}}'
expect_bad "injury.passive_moments[0]: no published passive moment for 'l_ankle_rotation'" -c moments.json
cfg refuse.json '{"injury": {"uncarried": "refuse"}, "scenarios": [{"name": "X", "knee_torque": 10, "passive": ["ankles", "hips"]}]}'
expect_bad "scenarios[0] (X).passive: the contacts cannot carry the constant-torque rows of 'l_hip_rotation', 'r_hip_rotation'" -c refuse.json
cfg uncarried.json '{"injury": {"uncarried": "ignore"}}'
expect_bad "injury.uncarried must be \"hold\" or \"refuse\"" -c uncarried.json
cfg damping.json '{"injury": {"damping": -0.1}}'
expect_bad "injury.damping must be in [0, 100]" -c damping.json
cfg hand_force.json '{"cost": {"hand_force": -1}}'
expect_bad "cost.hand_force must be >= 0 and finite" -c hand_force.json
cfg hand_force_nan.json '{"cost": {"hand_force": NaN}}'
expect_bad "'hand_force_nan.json': not valid JSON" -c hand_force_nan.json
cfg peak.json '{"cost": {"peak_hand_force": -2}}'
expect_bad "cost.peak_hand_force must be >= 0 and finite" -c peak.json
cfg env_name.json '{"environment": {"parameters": {"handle_z": {"lower": -0.1, "upper": 0.1}}}}'
expect_bad "'env_name.json': environment.parameters: no parameter called 'handle_z' (handles_x" -c env_name.json
cfg env_empty.json '{"environment": {"parameters": {"handles_z": {"lower": 0.1, "upper": -0.1}}}}'
expect_bad "environment.parameters.handles_z: empty bounds [0.100000, -0.100000]" -c env_empty.json
cfg env_zero.json '{"environment": {"parameters": {"final_seat_z": {"lower": 0.05, "upper": 0.2}}}}'
expect_bad "environment.parameters.final_seat_z: bounds [0.050000, 0.200000] m must hold 0" -c env_zero.json
cfg env_missing.json '{"environment": {"parameters": {"handles_x": {"lower": -0.1}}}}'
expect_bad "environment.parameters.handles_x: needs \"lower\" and \"upper\"" -c env_missing.json
cfg env_key.json '{"environment": {"parameters": {"handles_x": {"lower": -0.1, "upper": 0.1, "weight": 3}}}}'
expect_bad "unknown key 'environment.parameters.handles_x.weight'" -c env_key.json
cfg env_reg.json '{"environment": {"parameters": {"handles_x": {"lower": -0.1, "upper": 0.1, "regularization": -1}}}}'
expect_bad "environment.parameters.handles_x.regularization must be >= 0" -c env_reg.json
cfg env_transfer.json '{"environment": {"parameters": {"handles_x": {"lower": -0.1, "upper": 0.1}}}}'
expect_bad "--transfer with environment.parameters in 'env_transfer.json'" -c env_transfer.json --transfer whole
expect_bad "the lift study's output folder" --transfer out
expect_bad "spt config: '.' is a folder" -c .
expect_bad "cannot open" -c no_such_file.json
expect_bad "command line: spt config: scenarios[1] (Sc2).knee_torque must be finite" --knee-torque nan
expect_bad "command line: spt config: subject.mass/height: human model: mass must be in (0, 1000] kg, not inf" --mass inf
expect_bad "mass must be in (0, 1000] kg" --mass 3e9
expect_bad "height must be in (0, 3] m" --height -1
expect_bad "Could not convert: --threads = 5.5" --threads 5.5
expect_bad "--frobnicate" --frobnicate
expect_bad "--progress-every must be >= 1" --progress-every 0
expect_bad "unknown scenario 'Sc9'" -s Sc9
expect_bad "solution: cannot open" --initial no_such_solution.json
cfg nox.json '{"y": 1}'
expect_bad "has no array \"x\"" --initial nox.json
rm -rf out
echo x > a_file
"$exe" -q -o a_file -s Sc1 > stdout.txt 2> stderr.txt
rc=$?
if [ $rc -ne 2 ] || ! grep -qF "exists and is not a folder" stderr.txt; then
  echo "FAIL: -o a_file: exit $rc $(cat stderr.txt)"; failures=$((failures + 1))
else echo "ok: -o a_file"; fi

# Outputs that cannot be written (a folder where a file goes): exit 3, the table and the study summary
# keep the scenario's own status, no .tmp left.
rm -rf out && mkdir -p out/Sc1_skeleton.csv out/study_summary.csv
"$exe" -q -o out -s Sc1 --max-iterations 2 -j 2 > stdout.txt 2> stderr.txt
rc=$?
if [ $rc -ne 3 ]; then echo "FAIL (exit $rc, expected 3) write failure"; cat stderr.txt; failures=$((failures + 1)); fi
grep -qF "study_summary.csv" stderr.txt || { echo "FAIL: no message for study_summary.csv"; failures=$((failures + 1)); }
grep -qF "outputs not written" stdout.txt || { echo "FAIL: table lacks the write failure"; failures=$((failures + 1)); }
grep -qF "outputs not written" out/study_summary.json || { echo "FAIL: summary lacks it"; failures=$((failures + 1)); }
grep -qE "iteration limit|maximum|Iterations" out/study_summary.json || { echo "FAIL: the solve's own status is lost"; failures=$((failures + 1)); }
[ -f out/model.urdf ] || { echo "FAIL: no model.urdf"; failures=$((failures + 1)); }
if [ -n "$(find out -name '*.tmp')" ]; then echo "FAIL: stray .tmp: $(find out -name '*.tmp')"; failures=$((failures + 1)); fi
echo "write-failure run: exit $rc"

[ -f out/Sc1_summary.json ] || { echo "FAIL: one unwritable file cost the others"; failures=$((failures + 1)); }

# Issue 32: only regular files of bounded size are read; --initial is read and checked fully before any
# work (size, finite values, the duration within its bounds): exit 2 and nothing written.
expect_bad "spt config: '/dev/zero' is not a regular file" -c /dev/zero
mkfifo fifo.json
expect_bad "spt config: 'fifo.json' is not a regular file" -c fifo.json
expect_bad "solution: '/dev/zero' is not a regular file" --initial /dev/zero
expect_bad "solution: 'fifo.json' is not a regular file" --initial fifo.json
head -c 17000000 /dev/zero | tr '\0' ' ' > big.json
expect_bad "is larger than 16777216 bytes" --initial big.json
cfg short.json '{"x": [1, 2]}'
expect_bad "has 2 variables, the problem" -s Sc1 --initial short.json
n=$(sed -n 's/.*the problem \([0-9]*\) .*/\1/p' stderr.txt)
[ -n "$n" ] || { echo "FAIL: no problem size in: $(cat stderr.txt)"; failures=$((failures + 1)); n=3; }
solution() { /usr/bin/python3 -c 'import json, sys; n = int(sys.argv[1]); print(json.dumps({"x": [0.0] * (n - 1) + [json.loads(sys.argv[2])]}))' "$n" "$1" > "$2"; }
for t in -1 0 1e308; do
  solution "$t" "t_$t.json"
  expect_bad "the duration T = " -s Sc1 --initial "t_$t.json"
done
printf '{"x": ["a"]}' > word.json
expect_bad "\"x\"[0] must be a finite number" --initial word.json
printf '{"x": [1e999]}' > inf.json
expect_bad "not valid JSON" --initial inf.json
# Two studies into one folder: the second is refused (exit 2), the first's files untouched.
rm -rf busy && mkdir -p busy
flock busy/.study.lock sleep 20 &
holder=$!
sleep 0.5
"$exe" -q -o busy -s Sc1 --max-iterations 1 > stdout.txt 2> stderr.txt
rc=$?
kill "$holder" 2>/dev/null
wait "$holder" 2>/dev/null
if [ $rc -eq 2 ] && grep -qF "another study is writing into this folder" stderr.txt && [ -z "$(ls busy)" ]; then
  echo "ok: a second study into a busy folder"
else echo "FAIL: busy folder: exit $rc $(cat stderr.txt) $(ls busy)"; failures=$((failures + 1)); fi

echo "$failures failure(s)"
[ "$failures" -eq 0 ]
