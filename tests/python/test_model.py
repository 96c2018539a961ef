# Models: URDF load / save / to_string, names <-> indices, limits, locked joints, sample models, errors.
import os
import re

import numpy as np
import pytest

import mcmotion
from conftest import fixed_state


def test_names_and_indices(human38):
    m = human38
    assert m.nq == m.nv == 38 and len(m.coordinate_names) == m.nv and len(m.body_names) == m.nbodies
    for k, name in enumerate(m.coordinate_names):
        assert m.idx_v(name) == k and m.coordinate_name(k) == name
    for b, name in enumerate(m.body_names[1:], start=1):
        assert m.body_id(name) == b and m.body_name(b) == name
        assert m.parent(name) == m.parents[b] and b in m.children(m.parents[b])
    for f, name in enumerate(m.frame_names):
        assert m.frame_id(name) == f and m.frame(name).name == name and m.frame(f).body < m.nbodies
    assert m.joint_type(1) == mcmotion.JointType.FLOATING
    assert m.lower_position_limit.shape == (m.nv,) and not m.effort_limit.flags.writeable
    assert abs(m.total_mass() - sum(m.inertia(b).mass for b in range(m.nbodies))) < 1e-12
    with pytest.raises(ValueError, match="unknown body 'nope'"):
        m.body_id("nope")
    with pytest.raises(IndexError):
        m.coordinate_name(m.nv)
    with pytest.raises(IndexError):
        m.inertia(-1)


def test_urdf_round_trip(human38, data_dir, tmp_path):
    text = mcmotion.urdf.to_string(human38)
    again = mcmotion.urdf.load_from_string(text)
    path = tmp_path / "saved.urdf"
    mcmotion.urdf.save(human38, str(path))
    from_file = mcmotion.urdf.load(str(path))
    q, v, a = fixed_state(human38.nv)
    ref = mcmotion.rnea(human38, human38.create_data(), q, v, a).copy()
    for m in (again, from_file):
        assert m.nv == human38.nv and m.coordinate_names == human38.coordinate_names
        np.testing.assert_allclose(mcmotion.rnea(m, m.create_data(), q, v, a), ref, rtol=1e-12, atol=1e-10)
    assert os.listdir(tmp_path) == ["saved.urdf"]  # atomic write: no temporary left
    fixed = mcmotion.urdf.load(os.path.join(data_dir, "human38.urdf"), floating_base=False)
    assert fixed.nv == human38.nv - 6 and fixed.joint_type(1) == mcmotion.JointType.REVOLUTE


def test_urdf_errors_are_value_errors(tmp_path):
    with pytest.raises(ValueError, match="urdf: cannot open .*missing.urdf.*No such file"):
        mcmotion.urdf.load(str(tmp_path / "missing.urdf"))
    with pytest.raises(ValueError, match="urdf"):
        mcmotion.urdf.load_from_string("<robot name='r'><link name='a'><inertial><mass value='x'/></inertial></link></robot>")
    with pytest.raises(ValueError, match="urdf"):
        mcmotion.urdf.load_from_string("not xml at all \xff")
    with pytest.raises(OSError, match="cannot write"):
        mcmotion.urdf.save(mcmotion.sample_models.pendulum(), str(tmp_path / "no_dir" / "x.urdf"))


def test_lock_joints_and_limits(human38):
    q, v, a = fixed_state(human38.nv)
    neck = [n for n in human38.joint_names if "neck" in n]
    reduced = mcmotion.lock_joints(human38, neck, q)
    assert len(neck) == 3 and reduced.nv == human38.nv - sum(human38.joint_nv(n) for n in neck)
    assert abs(reduced.total_mass() - human38.total_mass()) < 1e-12
    qr = mcmotion.reduce_configuration(human38, reduced, q)
    assert qr.shape == (reduced.nv,)
    knee = [n for n in human38.coordinate_names if "knee" in n][0]
    limited = human38.with_position_limits(knee, -0.5, 0.5).with_effort_limit(knee, 12.0)
    k = human38.idx_v(knee)
    assert limited.lower_position_limit[k] == -0.5 and limited.effort_limit[k] == 12.0
    with pytest.raises(ValueError, match="lower <= upper"):
        human38.with_position_limits(knee, 1.0, -1.0)
    with pytest.raises(ValueError, match="positive"):
        human38.with_effort_limit(knee, 0.0)


def test_sample_models_and_a_pendulum_in_closed_form():
    p = mcmotion.sample_models.pendulum(2.0, 0.5)
    d = p.create_data()
    # tau = m l^2 a + m g l sin(q) for a point mass hanging below a y hinge
    q, a = np.array([0.3]), np.array([1.5])
    tau = mcmotion.rnea(p, d, q, np.zeros(1), a)[0]
    assert abs(tau - (2.0 * 0.25 * 1.5 + 2.0 * 9.81 * 0.5 * np.sin(0.3))) < 1e-12
    assert mcmotion.sample_models.free_body().nv == 6
    assert mcmotion.sample_models.double_pendulum().nv == 2


def test_spatial_algebra():
    R = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    M = mcmotion.SE3(R, [1.0, 2.0, 3.0])
    np.testing.assert_allclose((M * M.inverse()).homogeneous, np.eye(4), atol=1e-15)
    np.testing.assert_allclose(M.act_inv(M.act(np.array([0.1, 0.2, 0.3]))), [0.1, 0.2, 0.3], atol=1e-15)
    v, f = mcmotion.Motion([1, 2, 3], [0.1, 0.2, 0.3]), mcmotion.Force([4, 5, 6], [0.4, 0.5, 0.6])
    assert abs(M.act(f).dot(M.act(v)) - f.dot(v)) < 1e-12  # power is frame independent
    np.testing.assert_allclose(M.action() @ v.vector, M.act(v).vector, atol=1e-14)
    with pytest.raises(ValueError, match="not a rotation"):
        mcmotion.SE3(2 * R, [0, 0, 0])
    with pytest.raises(ValueError, match="not finite"):
        mcmotion.SE3(R, [np.inf, 0, 0])


def public_functions():
    for module in (mcmotion, mcmotion.urdf, mcmotion.mjcf, mcmotion.sample_models, mcmotion.human, mcmotion.spt):
        for name in dir(module):
            f = getattr(module, name)
            if not name.startswith("_") and type(f).__name__ == "builtin_function_or_method":
                yield f"{module.__name__}.{name}", f


def test_every_function_has_a_docstring():
    for name, f in public_functions():
        # pybind11 puts the signature(s) first; what follows them is ours
        short = name.rsplit(".", 1)[1]
        signature = re.compile(rf"^(\d+\. )?{short}\(|^Overloaded function\.$")
        text = [line for line in f.__doc__.splitlines() if line.strip() and not signature.match(line)]
        assert text, f"{name} has no docstring"
    assert "Inverse dynamics" in mcmotion.rnea.__doc__ and "(nv,)" in mcmotion.rnea.__doc__
    from mcmotion.urdf import load  # submodules are importable by name too
    assert load is mcmotion.urdf.load


def test_mjcf_export(human38, tmp_path):
    # MuJoCo itself checks the export (tests/test_mjcf_mujoco.cpp); here: the binding's options and errors.
    text = mcmotion.mjcf.to_string(human38)
    joints = re.findall(r'<joint name="([^"]+)"', text)
    assert joints == [human38.coordinate_name(k) for k in range(human38.nv)]  # qpos order = q order
    assert text.count("<motor ") == human38.nv - 6  # all but the floating base's
    tree = mcmotion.sample_models.all_joints_tree()  # it has frames (human38's are all body frames)
    assert "<site " in mcmotion.mjcf.to_string(tree) and "<site " not in mcmotion.mjcf.to_string(tree, frame_sites=False)
    bare = mcmotion.mjcf.to_string(human38, frame_sites=False, segment_geoms=False, motors=False, timestep=0.001)
    assert "<motor " not in bare and "<geom name" not in bare and 'timestep="0.001"' in bare
    path = tmp_path / "m.xml"
    mcmotion.mjcf.save(human38, str(path))
    assert path.read_text() == text and not list(tmp_path.glob("*.tmp"))
    with pytest.raises(OSError):
        mcmotion.mjcf.save(human38, str(tmp_path / "no_dir" / "m.xml"))
    with pytest.raises(ValueError, match="timestep"):
        mcmotion.mjcf.to_string(human38, timestep=0.0)
    q = np.zeros((3, human38.nv))
    keys = mcmotion.mjcf.keyframes_to_string("m.xml", [0.0, 0.1, 0.2], q, v=q, prefix="k")
    assert keys.count("<key ") == 3 and 'name="k2"' in keys and '<include file="m.xml"/>' in keys
    q[1, 2] = np.nan
    with pytest.raises(ValueError, match="not finite"):
        mcmotion.mjcf.keyframes_to_string("m.xml", [0.0, 0.1, 0.2], q)
    with pytest.raises(ValueError, match="rows of q"):
        mcmotion.mjcf.keyframes_to_string("m.xml", [0.0, 0.1], np.zeros((3, 2)))
