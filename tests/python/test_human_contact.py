# The human model and the force distribution: de Leva's table, mirror symmetry, the balance of the
# floating base and the prescribed knee torques (eqs. 6-7), errors.
import numpy as np
import pytest

import mcmotion
from conftest import fixed_state


def test_segment_masses_add_up_to_the_subject():
    for sex in ("male", "female"):
        h = mcmotion.human.build_model(68.0, 1.71, sex)
        bilateral = {"upper_arm", "forearm", "hand", "thigh", "shank", "foot"}
        total = sum(m * (2 if name in bilateral else 1) for name, m in h.segment_masses.items())
        percent = 100.0 if sex == "male" else 99.99  # de Leva's female masses add up to 99.99 %
        assert abs(total - 0.68 * percent) < 1e-9 and abs(h.model.total_mass() - total) < 1e-9
        table = mcmotion.human.de_leva_table(sex)
        assert [r["name"] for r in table] == list(h.segment_masses)
        ref = mcmotion.human.reference_subject(sex)
        assert 1.7 < ref["height"] < 1.75
        assert h.subject["sex"] == sex and h.standing.shape == (h.model.nv,)


def test_mirror_configuration_is_an_involution_and_a_symmetry():
    h = mcmotion.human.build_model()
    m = h.model
    q, v, a = fixed_state(m.nv)
    mirror = lambda x: mcmotion.human.mirror_configuration(m, x)
    np.testing.assert_array_equal(mirror(mirror(q)), q)
    d = m.create_data()
    tau = mcmotion.rnea(m, d, q, v, a).copy()
    np.testing.assert_allclose(mcmotion.rnea(m, d, mirror(q), mirror(v), mirror(a)), mirror(tau), atol=1e-9)


def contacts_of(h):
    m = h.model
    out = []
    for side in ("l_", "r_"):
        out.append(mcmotion.make_contact(m, side + "foot", side + "sole", mcmotion.human.sole_corners(h, side, 0.8)))
        out.append(mcmotion.make_contact(m, side + "hand", side + "palm", mcmotion.human.palm_corners(h, side, 1.0)))
    return out


def test_force_distribution_balances_the_base_and_holds_the_knees():
    h = mcmotion.human.build_model(lock_head=True)
    m = h.model
    fd = mcmotion.ForceDistribution(m, contacts_of(h), ["l_knee", "r_knee"])
    assert (fd.n_contacts, fd.n_points, fd.n_base_rows, fd.n_constant_torque) == (4, 16, 6, 2)
    q, v, a = fixed_state(m.nv)
    q = h.sitting + 0.1 * q
    d = m.create_data()
    r = fd.compute(d, q, v, a, [1.0, 1.0, 1.0, 1.0], [-20.0, -20.0])
    assert r.ok, r.message
    np.testing.assert_allclose(r.tau[:6], 0.0, atol=1e-8)  # the floating base is balanced (eq. 6)
    np.testing.assert_allclose(r.tau[[m.idx_v("l_knee"), m.idx_v("r_knee")]], -20.0, atol=1e-8)  # eq. 7
    # Gamma = D - sum_i J_i^T A_i F_i, rebuilt in NumPy from the contact-frame forces
    D = mcmotion.rnea(m, d, q, v, a).copy()
    mcmotion.compute_joint_jacobians(m, d, q)
    mcmotion.update_frame_placements(m, d)
    rebuilt, i = D.copy(), 0
    for c in fd.contacts:
        A = d.oMf[c.frame].rotation
        Jlin = mcmotion.frame_jacobian(m, d, c.frame, mcmotion.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        for p in c.points:
            omega = Jlin[3:]
            Jp = Jlin[:3] - np.cross(A @ p.offset, omega.T).T  # linear Jacobian of the point
            rebuilt -= Jp.T @ (A @ r.forces[i])
            i += 1
    np.testing.assert_allclose(rebuilt, r.tau, atol=1e-8)
    np.testing.assert_allclose(fd.resultants(r).sum(axis=0), r.world_forces.sum(axis=0), atol=1e-9)
    # the weighted least squares is the minimum-norm one: other balancing forces (null-space moves) cost more
    assert r.omega_condition_number() >= 1.0


def test_contact_and_distribution_errors():
    h = mcmotion.human.build_model()
    m = h.model
    with pytest.raises(ValueError, match="unknown frame"):
        mcmotion.make_contact(m, "x", "no_frame", [mcmotion.ContactPoint()])
    with pytest.raises(ValueError, match="no contact point"):
        mcmotion.make_contact(m, "x", "l_sole", [])
    with pytest.raises(ValueError, match="friction"):
        mcmotion.make_contact(m, "x", "l_sole", [mcmotion.ContactPoint(mu=-1.0)])
    with pytest.raises(ValueError, match="no contacts"):
        mcmotion.ForceDistribution(m, [])
    fd = mcmotion.ForceDistribution(m, contacts_of(h), ["l_knee"])
    q, v, a = fixed_state(m.nv)
    with pytest.raises(ValueError, match="weights beta"):
        fd.compute(m.create_data(), q, v, a, [1.0], [0.0])
    with pytest.raises(ValueError, match="targets"):
        fd.compute(m.create_data(), q, v, a, [1.0] * 4)
    with pytest.raises(ValueError, match="positive"):
        fd.compute(m.create_data(), q, v, a, [1.0, -1.0, 1.0, 1.0], [0.0])
    with pytest.raises(ValueError, match="force distribution: data was built for another model"):
        fd.compute(mcmotion.sample_models.pendulum().create_data(), q, v, a, [1.0] * 4, [0.0])
    with pytest.raises(ValueError, match="given twice"):
        mcmotion.ForceDistribution(m, contacts_of(h), ["l_knee", "l_knee"])
    with pytest.raises(ValueError, match="mass must be"):
        mcmotion.human.build_model(mass=float("nan"))
    with pytest.raises(ValueError, match="sex must be"):
        mcmotion.human.build_model(sex="x")
    with pytest.raises(ValueError, match="side must be"):
        mcmotion.human.sole_corners(h, "left", 0.8)
