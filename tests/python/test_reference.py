# The bound functions give the C++ library's values (reference_values.cpp) on the same inputs.
import numpy as np

import mcmotion
from conftest import assert_close, fixed_state


def test_state_matches_the_cpp_one(reference, human38):
    q, v, a = fixed_state(human38.nv)
    ref = reference["human38"]  # NumPy's sin and the C++ library's may differ in the last bit
    assert_close(q, ref["q"], 0, 1e-15)
    assert_close(v, ref["v"], 0, 1e-15)
    assert_close(a, ref["a"], 0, 1e-15)


def test_dynamics_equal_the_cpp_values(reference, human38):
    ref = reference["human38"]
    m, d = human38, mcmotion.Data(human38)
    q, v, a = (np.array(ref[k]) for k in "qva")
    tau = mcmotion.rnea(m, d, q, v, a)
    assert_close(tau, ref["tau"], 0, 0)  # the same code on the same inputs: bit for bit
    assert abs(np.abs(tau).sum() - ref["tau_abs_sum"]) < 1e-13 * ref["tau_abs_sum"]  # summation order differs
    fext = np.zeros((m.nbodies, 6))
    for b in range(1, m.nbodies):
        fext[b] = [b, -0.5 * b, 2.0, 0.1, 0.2, -0.3 * b]
    assert_close(mcmotion.rnea(m, d, q, v, a, fext), ref["tau_fext"], 0, 0)
    forces = [mcmotion.Force(row[:3], row[3:]) for row in fext]
    assert_close(mcmotion.rnea(m, d, q, v, a, forces), ref["tau_fext"], 0, 0)
    assert_close(mcmotion.crba(m, d, q), ref["M"], 0, 0)
    assert_close(mcmotion.nonlinear_effects(m, d, q, v), ref["nle"], 0, 0)
    assert_close(mcmotion.compute_generalized_gravity(m, d, q), ref["g"], 0, 0)
    dq, dv, M = mcmotion.compute_rnea_derivatives(m, d, q, v, a)
    assert_close(dq, ref["dtau_dq"], 0, 0)
    assert_close(dv, ref["dtau_dv"], 0, 0)
    assert_close(M, ref["M"], 1e-13, 1e-13)  # the derivative pass forms M in the world frame
    frame = ref["frame"]
    J = mcmotion.compute_frame_jacobian(m, d, q, frame, mcmotion.ReferenceFrame.LOCAL_WORLD_ALIGNED)
    assert_close(J, ref["frame_jacobian_lwa"], 0, 0)
    mcmotion.forward_kinematics(m, d, q, v, a)
    oMf = mcmotion.frame_placement(m, d, frame)
    assert_close(oMf.rotation, ref["frame_rotation"], 0, 0)
    assert_close(oMf.translation, ref["frame_translation"], 0, 0)
    assert_close(mcmotion.frame_velocity(m, d, m.frame_id(frame)).vector, ref["frame_velocity_local"], 0, 0)
    assert_close(mcmotion.frame_classical_acceleration(m, d, frame).vector, ref["frame_classical_acceleration"], 0, 0)
    assert_close(mcmotion.center_of_mass(m, d, q), ref["com"], 0, 0)
    assert_close(mcmotion.jacobian_center_of_mass(m, d, q), ref["Jcom"], 0, 0)


def test_force_distribution_equals_the_cpp_values(reference):
    ref = reference["distribution"]
    h = mcmotion.human.build_model(lock_head=True)
    m = h.model
    contacts = []
    for side in ("l_", "r_"):
        contacts.append(mcmotion.make_contact(m, side + "foot", side + "sole", mcmotion.human.sole_corners(h, side, 0.8, 1.0)))
        contacts.append(mcmotion.make_contact(m, side + "hand", side + "palm", mcmotion.human.palm_corners(h, side, 1.0, 1.0)))
    fd = mcmotion.ForceDistribution(m, contacts, ["l_knee", "r_knee"])
    r = fd.compute(m.create_data(), ref["q"], ref["v"], ref["a"], ref["beta"], ref["targets"])
    assert r.ok == ref["ok"] and r.ok
    assert_close(r.tau, ref["tau"], 0, 0)
    assert_close(r.forces, ref["forces"], 0, 0)
    assert_close(r.multipliers, ref["multipliers"], 0, 0)


def test_spline_equals_the_cpp_values(reference):
    ref = reference["spline"]
    s = mcmotion.SplineTrajectory(mcmotion.KnotVector.clamped_uniform(5, 9), np.array(ref["control_points"]), ref["duration"])
    assert_close(s.evaluate(ref["t"], 3), ref["evaluate"], 0, 0)
