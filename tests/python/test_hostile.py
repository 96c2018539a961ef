# Hostile input to the bindings (issue 32 items 13-15): a Data of another model is refused by every
# function that takes one (no memory corruption), strict conversions (complex, strings, shapes), index
# ranges beyond int32, overflowing results, a NUL in a path, and a study started from its own callback.
import os

import numpy as np
import pytest

import mcmotion


@pytest.fixture(scope="module")
def two_models():
    h = mcmotion.human.build_model(68.0, 1.70, "female", lock_head=True)
    b = mcmotion.sample_models.pendulum()
    assert b.nv != h.model.nv
    return h, b


def calls_taking_data(h, frame):
    """Every bound function that takes (model, data, ...): name and a call with valid other arguments."""
    model = h.model
    z = np.zeros(model.nv)
    rf = mcmotion.ReferenceFrame.LOCAL
    contacts = [mcmotion.make_contact(model, s + "foot", s + "sole", mcmotion.human.sole_corners(h, s, 0.8))
                for s in ("l_", "r_")]
    fd = mcmotion.ForceDistribution(model, contacts)
    return {
        "forward_kinematics(q)": lambda d: mcmotion.forward_kinematics(model, d, z),
        "forward_kinematics(q, v)": lambda d: mcmotion.forward_kinematics(model, d, z, z),
        "forward_kinematics(q, v, a)": lambda d: mcmotion.forward_kinematics(model, d, z, z, z),
        "update_frame_placements": lambda d: mcmotion.update_frame_placements(model, d),
        "frame_placement": lambda d: mcmotion.frame_placement(model, d, frame),
        "frame_velocity": lambda d: mcmotion.frame_velocity(model, d, frame, rf),
        "frame_acceleration": lambda d: mcmotion.frame_acceleration(model, d, frame, rf),
        "frame_classical_acceleration": lambda d: mcmotion.frame_classical_acceleration(model, d, frame),
        "frame_jdot_v": lambda d: mcmotion.frame_jdot_v(model, d, frame, rf),
        "compute_joint_jacobians": lambda d: mcmotion.compute_joint_jacobians(model, d, z),
        "frame_jacobian": lambda d: mcmotion.frame_jacobian(model, d, frame, rf),
        "compute_frame_jacobian": lambda d: mcmotion.compute_frame_jacobian(model, d, z, frame, rf),
        "rnea": lambda d: mcmotion.rnea(model, d, z, z, z),
        "nonlinear_effects": lambda d: mcmotion.nonlinear_effects(model, d, z, z),
        "compute_generalized_gravity": lambda d: mcmotion.compute_generalized_gravity(model, d, z),
        "crba": lambda d: mcmotion.crba(model, d, z),
        "compute_rnea_derivatives": lambda d: mcmotion.compute_rnea_derivatives(model, d, z, z, z),
        "center_of_mass(q)": lambda d: mcmotion.center_of_mass(model, d, z),
        "center_of_mass(q, v)": lambda d: mcmotion.center_of_mass(model, d, z, z),
        "jacobian_center_of_mass": lambda d: mcmotion.jacobian_center_of_mass(model, d, z),
        "contact_placement_residual": lambda d: mcmotion.contact_placement_residual(model, d, contacts[0]),
        "ForceDistribution.compute": lambda d: fd.compute(d, z, z, z, np.ones(fd.n_contacts)),
    }


def test_every_function_taking_data_refuses_another_models_data(two_models):
    h, b = two_models
    a = h.model
    frame = a.nframes - 1
    calls = calls_taking_data(h, frame)
    # Every bound function with a `data` argument is in the list.
    bound = set()
    for mod in (mcmotion,):
        for name in dir(mod):
            f = getattr(mod, name)
            if callable(f) and "data: mcmotion.Data" in (getattr(f, "__doc__", "") or ""):
                bound.add(name)
    listed = {k.split("(")[0] for k in calls}
    assert bound <= listed, bound - listed
    own = a.create_data()
    for name, call in calls.items():
        call(own)  # valid with its own data
        other = b.create_data()
        with pytest.raises(ValueError, match="data was built for another model|another model"):
            call(other)
    # and the process is still sound: a fresh computation is exact
    assert np.allclose(mcmotion.rnea(a, own, np.zeros(a.nv), np.zeros(a.nv), np.zeros(a.nv)),
                       mcmotion.compute_generalized_gravity(a, a.create_data(), np.zeros(a.nv)))


def test_strict_conversions(two_models):
    m = two_models[0].model
    d = m.create_data()
    z = np.zeros(m.nv)
    with pytest.raises(TypeError, match="complex"):
        mcmotion.rnea(m, d, z + 1j, z, z)
    with pytest.raises(TypeError, match="real numbers"):
        mcmotion.rnea(m, d, np.array(["0"] * m.nv), z, z)
    with pytest.raises(TypeError, match="real numbers"):
        mcmotion.rnea(m, d, [object()] * m.nv, z, z)
    with pytest.raises(TypeError, match="1-D"):
        mcmotion.rnea(m, d, np.zeros((m.nv, 1)), z, z)
    with pytest.raises(TypeError):
        mcmotion.rnea(m, d, None, z, z)
    with pytest.raises(ValueError, match="size"):
        mcmotion.rnea(m, d, np.zeros(m.nv + 1), z, z)
    with pytest.raises(ValueError, match="not finite"):
        mcmotion.rnea(m, d, np.full(m.nv, np.nan), z, z)
    with pytest.raises(TypeError, match="complex"):
        mcmotion.rnea(m, d, z, z, z, fext=np.zeros((m.nbodies, 6)) + 1j)
    with pytest.raises(TypeError, match="2-D"):
        mcmotion.rnea(m, d, z, z, z, fext=np.zeros(6))
    # accepted: lists, ints, bools, non-contiguous views, the same values as float64
    ref = mcmotion.rnea(m, d, z, z, z).copy()
    assert np.array_equal(mcmotion.rnea(m, d, [0] * m.nv, np.zeros(2 * m.nv)[::2], np.zeros(m.nv, dtype=bool)), ref)


def test_indices_beyond_int32_are_index_errors(two_models):
    m = two_models[0].model
    d = m.create_data()
    mcmotion.forward_kinematics(m, d, np.zeros(m.nv))
    for i in (2**31, 2**63, 2**80, -1, -2**70):
        with pytest.raises(IndexError, match="out of range"):
            mcmotion.frame_placement(m, d, i)
        with pytest.raises(IndexError, match="out of range"):
            m.parent(i)
    assert mcmotion.frame_placement(m, d, np.int64(0)) is not None


def test_overflowing_results_are_errors_not_nan(two_models):
    m = two_models[0].model
    d = m.create_data()
    z = np.zeros(m.nv)
    big = np.full(m.nv, 1e200)
    with pytest.raises(ValueError, match="not finite"):
        mcmotion.rnea(m, d, z, big, z)
    with pytest.raises(ValueError, match="not finite"):
        mcmotion.nonlinear_effects(m, d, z, big)
    with pytest.raises(ValueError, match="not finite"):
        mcmotion.compute_rnea_derivatives(m, d, z, big, z)
    # the documented range: states up to 1e100 give finite torques
    assert np.all(np.isfinite(mcmotion.rnea(m, d, z, np.full(m.nv, 1e100), np.full(m.nv, 1e100))))


def test_nul_in_a_path_is_refused(two_models, tmp_path):
    m = two_models[1]
    for save in (mcmotion.urdf.save, mcmotion.mjcf.save):
        with pytest.raises(ValueError, match="NUL"):
            save(m, str(tmp_path / "a.xml") + "\0b")
    assert not list(tmp_path.iterdir())
    with pytest.raises(ValueError, match="NUL"):
        mcmotion.urdf.load(str(tmp_path / "a.urdf") + "\0b")
    with pytest.raises(ValueError, match="NUL|embedded null"):
        mcmotion.spt.load_config(str(tmp_path / "c.json") + "\0b")
    with pytest.raises(ValueError, match="not a regular file"):
        mcmotion.spt.load_config("/dev/zero")
    fifo = tmp_path / "fifo.json"
    os.mkfifo(fifo)
    with pytest.raises(ValueError, match="not a regular file"):
        mcmotion.spt.load_config(str(fifo))


def test_a_study_started_from_its_own_callback_is_refused():
    cfg = mcmotion.spt.default_config()
    cfg["solver"]["max_iterations"] = 1
    seen = []

    def progress(scenario, info):
        try:
            mcmotion.spt.run_scenario(cfg, "Sc5")
        except RuntimeError as e:
            seen.append(str(e))
        return False  # stop the outer solve at once

    mcmotion.spt.run_scenario(cfg, "Sc5", progress=progress)
    assert seen and "already running in this thread" in seen[0], seen
    # and the next study runs normally
    r = mcmotion.spt.run_scenario(cfg, "Sc5")
    assert r["iterations"] >= 0


def test_a_solution_vector_is_converted_strictly():
    cfg = mcmotion.spt.default_config()
    with pytest.raises(TypeError, match="complex"):
        mcmotion.spt.Solution(cfg, "Sc5", np.zeros(320) + 1j)
    with pytest.raises(TypeError, match="real numbers"):
        mcmotion.spt.Solution(cfg, "Sc5", np.array([object()] * 320))
    with pytest.raises(TypeError, match="1-D"):
        mcmotion.spt.Solution(cfg, "Sc5", np.zeros((320, 1)))
    with pytest.raises(ValueError, match="variables"):
        mcmotion.spt.Solution(cfg, "Sc5", np.zeros(3))
