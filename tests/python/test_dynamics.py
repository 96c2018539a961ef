# Derivatives and identities checked in NumPy, independently of the C++ tests: central finite differences
# of rnea, frame placements and the centre of mass; M a + nle = rnea; the external-force term.
import numpy as np
import pytest

import mcmotion
from conftest import fixed_state


def central_difference(f, x, h=1e-6):
    cols = []
    for k in range(x.size):
        e = np.zeros_like(x)
        e[k] = h
        cols.append((np.array(f(x + e)) - np.array(f(x - e))) / (2 * h))
    return np.stack(cols, axis=-1)


@pytest.fixture(params=["human38", "all_joints_tree"])
def model(request, human38):
    return human38 if request.param == "human38" else mcmotion.sample_models.all_joints_tree(11, 3)


def test_rnea_is_crba_plus_nonlinear_effects(model):
    d = mcmotion.Data(model)
    q, v, a = fixed_state(model.nv)
    tau = mcmotion.rnea(model, d, q, v, a).copy()
    M = mcmotion.crba(model, d, q).copy()
    nle = mcmotion.nonlinear_effects(model, d, q, v).copy()
    g = mcmotion.compute_generalized_gravity(model, d, q).copy()
    np.testing.assert_allclose(M @ a + nle, tau, atol=1e-9 * (1 + np.abs(tau).max()))
    np.testing.assert_allclose(M, M.T, atol=1e-12)
    assert np.linalg.eigvalsh(M).min() > 0
    np.testing.assert_allclose(mcmotion.rnea(model, d, q, 0 * v, 0 * a), g, atol=1e-12)


def test_rnea_derivatives_match_finite_differences(model):
    d = mcmotion.Data(model)
    q, v, a = fixed_state(model.nv)
    dq, dv, M = mcmotion.compute_rnea_derivatives(model, d, q, v, a)
    fq = central_difference(lambda x: mcmotion.rnea(model, d, x, v, a).copy(), q)
    fv = central_difference(lambda x: mcmotion.rnea(model, d, q, x, a).copy(), v)
    fa = central_difference(lambda x: mcmotion.rnea(model, d, q, v, x).copy(), a)
    scale = 1 + np.abs(fq).max()
    np.testing.assert_allclose(dq, fq, atol=1e-6 * scale)
    np.testing.assert_allclose(dv, fv, atol=1e-6 * scale)
    np.testing.assert_allclose(M, fa, atol=1e-6 * scale)


def test_frame_jacobians_match_finite_differences(model):
    d = mcmotion.Data(model)
    q, v, _ = fixed_state(model.nv)
    frame = model.nframes - 1

    def origin(x):
        mcmotion.forward_kinematics(model, d, x)
        return mcmotion.frame_placement(model, d, frame).translation

    J = mcmotion.compute_frame_jacobian(model, d, q, frame, mcmotion.ReferenceFrame.LOCAL_WORLD_ALIGNED)
    np.testing.assert_allclose(J[:3], central_difference(origin, q), atol=1e-7)
    # J v is the frame velocity in every reference frame
    mcmotion.forward_kinematics(model, d, q, v)
    for rf in (mcmotion.ReferenceFrame.LOCAL, mcmotion.ReferenceFrame.WORLD, mcmotion.ReferenceFrame.LOCAL_WORLD_ALIGNED):
        Jrf = mcmotion.compute_frame_jacobian(model, d, q, frame, rf)
        mcmotion.forward_kinematics(model, d, q, v)
        np.testing.assert_allclose(Jrf @ v, mcmotion.frame_velocity(model, d, frame, rf).vector, atol=1e-12)


def test_center_of_mass_jacobian_matches_finite_differences(model):
    d = mcmotion.Data(model)
    q, v, _ = fixed_state(model.nv)
    Jcom = mcmotion.jacobian_center_of_mass(model, d, q).copy()
    np.testing.assert_allclose(Jcom, central_difference(lambda x: mcmotion.center_of_mass(model, d, x).copy(), q), atol=1e-8)
    com, vcom = mcmotion.center_of_mass(model, d, q, v)
    np.testing.assert_allclose(vcom, Jcom @ v, atol=1e-12)


def test_external_forces_enter_through_the_body_jacobians(human38):
    m, d = human38, mcmotion.Data(human38)
    q, v, a = fixed_state(m.nv)
    tau0 = mcmotion.rnea(m, d, q, v, a).copy()
    body = m.body_id(m.body_names[-1])
    f = np.array([3.0, -2.0, 5.0, 0.4, -0.1, 0.2])
    fext = np.zeros((m.nbodies, 6))
    fext[body] = f
    # the body's own frame (a Body frame of the same name) gives J_local with f in body axes at its origin
    J = mcmotion.compute_frame_jacobian(m, d, q, m.body_names[-1], mcmotion.ReferenceFrame.LOCAL)
    np.testing.assert_allclose(mcmotion.rnea(m, d, q, v, a, fext), tau0 - J.T @ f, atol=1e-10)


def test_results_are_read_only_views_of_data(human38):
    m, d = human38, mcmotion.Data(human38)
    q, v, a = fixed_state(m.nv)
    tau = mcmotion.rnea(m, d, q, v, a)
    assert not tau.flags.writeable and not d.M.flags.writeable
    with pytest.raises(ValueError):
        tau[0] = 1.0
    kept = tau.copy()
    mcmotion.rnea(m, d, 0 * q, v, a)
    assert np.shares_memory(tau, d.tau) and not np.array_equal(tau, kept)  # a view follows the buffer
    del d  # the view keeps its Data alive
    assert np.isfinite(tau).all()


def test_bad_inputs_raise(human38):
    m, d = human38, mcmotion.Data(human38)
    q, v, a = fixed_state(m.nv)
    with pytest.raises(ValueError, match="q has size 3"):
        mcmotion.rnea(m, d, q[:3], v, a)
    with pytest.raises(ValueError, match="fext has 2 entries"):
        mcmotion.rnea(m, d, q, v, a, np.zeros((2, 6)))
    with pytest.raises(ValueError, match="shape"):
        mcmotion.rnea(m, d, q, v, a, np.zeros((m.nbodies, 5)))
    with pytest.raises(ValueError, match="not finite"):
        mcmotion.rnea(m, d, q, v, a, np.full((m.nbodies, 6), np.nan))
    with pytest.raises(ValueError, match="unknown frame"):
        mcmotion.frame_placement(m, d, "no_such_frame")
    with pytest.raises(IndexError):
        mcmotion.frame_placement(m, d, 10_000)
    with pytest.raises(ValueError):
        mcmotion.crba(m, mcmotion.Data(mcmotion.sample_models.pendulum()), q)  # data of another model
    with pytest.raises(TypeError):
        mcmotion.rnea(m, d, "q", v, a)
    with pytest.raises(ValueError, match="rnea: q is not finite"):
        mcmotion.rnea(m, d, np.full(m.nv, np.nan), v, a)
    with pytest.raises(ValueError, match="compute_rnea_derivatives: v is not finite"):
        mcmotion.compute_rnea_derivatives(m, d, q, np.full(m.nv, np.inf), a)
    with pytest.raises(ValueError, match="crba: q is not finite"):
        mcmotion.crba(m, d, np.full(m.nv, np.inf))


def test_any_array_like_input_is_accepted(human38):
    m, d = human38, mcmotion.Data(human38)
    q, v, a = fixed_state(m.nv)
    ref = mcmotion.rnea(m, d, q, v, a).copy()
    strided = np.zeros((m.nv, 2))
    strided[:, 1] = q  # a non-contiguous column: converted, same result
    np.testing.assert_array_equal(mcmotion.rnea(m, d, strided[:, 1], v, a), ref)
    np.testing.assert_array_equal(mcmotion.rnea(m, d, list(q), tuple(v), a.astype(np.float64)), ref)
    np.testing.assert_array_equal(mcmotion.rnea(m, d, np.zeros(m.nv, dtype=int), v, a),
                                  mcmotion.rnea(m, d, np.zeros(m.nv), v, a))
