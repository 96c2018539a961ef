# The SPT study from Python: one scenario with a small iteration budget, the documented arrays and
# shapes, the progress callback (stop, exceptions), solution files, configuration errors.
import json
import os

import numpy as np
import pytest

import mcmotion


def quick_config(iterations=3):
    cfg = mcmotion.spt.default_config()
    cfg["solver"]["max_iterations"] = iterations
    return cfg


@pytest.fixture(scope="module")
def solved(tmp_path_factory):
    out = tmp_path_factory.mktemp("spt")
    calls = []
    r = mcmotion.spt.run_scenario(quick_config(), "Sc5", output=str(out), progress=lambda s, i: calls.append((s, i)))
    return r, calls, out


def test_result_has_the_documented_arrays(solved):
    r, calls, _ = solved
    n, nv, n_points, n_contacts = 201, 35, 16, 4
    assert r["name"] == "Sc5" and r["knee_torque"] == 30.0 and r["iterations"] == 3
    assert r["status"].startswith("maximum iterations") and r["success"] is False
    assert r["time"].shape == (n,) and r["time"][0] == 0.0 and abs(r["time"][-1] - r["duration"]) < 1e-12
    for key in ("q", "v", "a", "tau"):
        assert r[key].shape == (n, nv), key
    assert r["point_forces"].shape == r["point_forces_local"].shape == (n, n_points, 3)
    assert r["resultants"].shape == (n, n_contacts, 3) and r["ok"].dtype == bool and r["ok"].all()
    assert len(r["coordinate_names"]) == nv and r["contact_names"] == ["right_foot", "left_foot", "right_hand", "left_hand"]
    assert len(r["point_names"]) == n_points and r["x"].ndim == 1
    for c, name in enumerate(r["contact_names"]):  # resultant = sum of the contact's point forces
        pts = [i for i, pc in enumerate(r["point_contacts"]) if pc == c]
        np.testing.assert_allclose(r["resultants"][:, c], r["point_forces"][:, pts].sum(axis=1), atol=1e-9)
    lead = np.linalg.norm(r["resultants"][:, r["contact_names"].index("left_hand")], axis=1)
    assert abs(lead.max() - r["peak_force_leading_hand"]) <= 0.05 * r["peak_force_leading_hand"]  # fine grid vs samples
    knee = r["coordinate_names"].index("l_knee")
    np.testing.assert_allclose(r["tau"][:, knee], -30.0, atol=1e-6)  # the passive knee holds its FES torque
    # ISB moments: the elbow's JCS is orthonormal with e1 the hinge, so its flexion is the elbow torque.
    assert r["isb_moments"].shape == (n, 14) and len(r["isb_moment_names"]) == 14
    for side in ("l_", "r_"):
        col = r["isb_moment_names"].index(side + "elbow_flexion")
        elbow = r["coordinate_names"].index(side + "elbow")
        np.testing.assert_allclose(r["isb_moments"][:, col], r["tau"][:, elbow], atol=1e-8)
    assert [c[1]["iteration"] for c in calls] == [0, 1, 2, 3] and all(c[0] == "Sc5" for c in calls)
    assert set(calls[0][1]) == {"iteration", "cost", "infeasibility", "dual_infeasibility", "seconds"}


def test_outputs_and_solution_file_agree_with_the_result(solved):
    r, _, out = solved
    names = sorted(os.listdir(out))
    for f in ("Sc5_solution.json", "Sc5_summary.json", "Sc5_trajectory.csv", "study_summary.json", "model.urdf"):
        assert f in names
    summary = json.loads((out / "Sc5_summary.json").read_text())
    assert summary["cost"] == r["cost"] and summary["peak_force_leading_hand"] == r["peak_force_leading_hand"]
    sol = mcmotion.spt.Solution(quick_config(), "Sc5", str(out / "Sc5_solution.json"))
    np.testing.assert_array_equal(sol.x, r["x"])
    times = np.array([0.0, 0.37 * sol.duration, sol.duration])
    e = sol.evaluate(times)
    np.testing.assert_array_equal(e["time"], times)
    np.testing.assert_array_equal(sol.evaluate(r["time"][[0, 100, 200]])["tau"], r["tau"][[0, 100, 200]])
    np.testing.assert_array_equal(sol.sample(201)["q"], r["q"])
    # the trajectory CSV holds the same motion
    csv = np.genfromtxt(out / "Sc5_trajectory.csv", delimiter=",", names=True)
    np.testing.assert_allclose(csv["tau_l_knee"], r["tau"][:, r["coordinate_names"].index("l_knee")], atol=1e-7)
    for k, name in enumerate(r["isb_moment_names"]):
        np.testing.assert_allclose(csv["isb_" + name], r["isb_moments"][:, k], rtol=1e-8, atol=1e-7)
    with pytest.raises(ValueError, match="outside"):
        sol.evaluate([sol.duration * 1.01])
    with pytest.raises(ValueError, match="variables"):
        mcmotion.spt.Solution(quick_config(), "Sc5", np.zeros(3))


def test_progress_callback_stops_and_raises(tmp_path):
    r = mcmotion.spt.run_scenario(quick_config(50), "Sc2", progress=lambda s, i: i["iteration"] < 1)
    assert r["iterations"] == 1 and "stopped by the callback" in r["status"]

    def interrupt(s, i):
        if i["iteration"] == 1:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        mcmotion.spt.run(quick_config(50), scenarios=["Sc6", "Sc7"], progress=interrupt, output=str(tmp_path / "o"))
    with pytest.raises(ZeroDivisionError):
        mcmotion.spt.run(quick_config(), scenarios=["Sc7"], progress=lambda s, i: 1 / 0)

    class NoTruth:
        def __bool__(self):
            raise RuntimeError("no truth value")

    with pytest.raises(RuntimeError, match="no truth value"):  # a callback's odd return value is its error
        mcmotion.spt.run(quick_config(), scenarios=["Sc7"], progress=lambda s, i: NoTruth())
    r = mcmotion.spt.run_scenario(quick_config(50), "Sc7", progress=lambda s, i: np.bool_(i["iteration"] < 2))
    assert r["iterations"] == 2


def test_concurrent_runs_from_threads_are_serialized_and_both_finish():
    import threading

    results, errors = {}, []

    def solve(name):
        try:
            results[name] = mcmotion.spt.run_scenario(quick_config(2), name)
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=solve, args=(n,)) for n in ("Sc3", "Sc4")]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors and sorted(results) == ["Sc3", "Sc4"]
    assert all(r["iterations"] == 2 and r["ok"].all() for r in results.values())


def test_configuration_errors_are_value_errors(tmp_path):
    bad = quick_config()
    bad["subject"]["mass"] = -3
    with pytest.raises(ValueError, match="subject.mass"):
        mcmotion.spt.check_config(bad)
    bad = quick_config()
    bad["solver"]["no_such_key"] = 1
    with pytest.raises(ValueError, match="no_such_key"):
        mcmotion.spt.run(bad)
    bad = quick_config()
    bad["friction"]["hands"] = float("nan")
    with pytest.raises(ValueError, match="not JSON"):
        mcmotion.spt.check_config(bad)
    with pytest.raises(ValueError, match="'Sc9' is not in the configuration"):
        mcmotion.spt.run_scenario(quick_config(), "Sc9")
    with pytest.raises(ValueError, match="knee_torque"):
        mcmotion.spt.run(quick_config(), knee_torque=float("inf"))
    path = tmp_path / "broken.json"
    path.write_text('{"subject": {"mass": 70, "mass": 71}}')
    with pytest.raises(ValueError, match="duplicate key"):
        mcmotion.spt.load_config(path)
    with pytest.raises(ValueError, match="cannot open"):
        mcmotion.spt.load_config(tmp_path / "missing.json")
    with pytest.raises(ValueError, match="is not a folder|not a folder"):
        (tmp_path / "file").write_text("x")
        mcmotion.spt.run(quick_config(), output=tmp_path / "file")
    assert not (tmp_path / "o").exists()
    with pytest.raises(OSError, match="mcmotion_cannot_write"):  # the folder cannot be made: before any solve
        mcmotion.spt.run(quick_config(), scenarios=["Sc1"], output="/proc/mcmotion_cannot_write")


def test_config_round_trip(spt_dir):
    paper = mcmotion.spt.load_config(os.path.join(spt_dir, "spt_paper.json"))
    assert paper == mcmotion.spt.default_config()
    assert [s["name"] for s in paper["scenarios"]] == ["Sc1", "Sc2", "Sc3", "Sc4", "Sc5", "Sc6", "Sc7"]


def test_whole_transfer_returns_its_phases(tmp_path):
    # Three iterations: neither the lift nor the transfer converges, so the transfer starts from the lift's
    # initial guess; the layout of the result is what is checked (test_spt_transfer solves one to the end).
    r = mcmotion.spt.run_scenario(quick_config(), "Sc5", output=str(tmp_path), transfer=True)
    t = r["transfer"]
    assert t["name"] == "Sc5" and t["iterations"] == 3 and t["success"] is False
    assert t["seats_from"] == "initial guess"
    assert [p["name"] for p in t["phases"]] == ["pre_lift", "lift", "post_lift"]
    assert t["phases"][0]["contacts"][-1] == "initial_seat" and "final_seat" not in t["phases"][1]["contacts"]
    assert abs(sum(p["duration"] for p in t["phases"]) - t["duration"]) < 1e-12
    n = t["time"].shape[0]
    assert n % 3 == 0 and t["q"].shape == (n, 35) and t["resultants"].shape == (n, len(t["contact_names"]), 3)
    assert list(t["phase"][: n // 3]) == [0] * (n // 3) and np.all(np.diff(t["time"]) >= 0)
    seat = t["contact_names"].index("initial_seat_l_buttock")
    assert np.all(t["resultants"][t["phase"] > 0, seat] == 0.0)  # no seat force once it is left
    assert t["isb_moments"].shape == (n, 14)
    for f in ("Sc5_summary.json", "Sc5_trajectory.csv", "transfer_summary.json", "model.xml"):
        assert (tmp_path / "transfer" / f).exists(), f
    summary = json.loads((tmp_path / "transfer" / "Sc5_summary.json").read_text())
    assert [p["name"] for p in summary["phases"]] == ["pre_lift", "lift", "post_lift"]
