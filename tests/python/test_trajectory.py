# B-spline trajectories: derivatives against finite differences, end values, errors.
import numpy as np
import pytest

import mcmotion


@pytest.fixture
def spline():
    P = np.sin(np.add.outer(np.arange(4.0), 0.7 * np.arange(10)))
    return mcmotion.SplineTrajectory(mcmotion.KnotVector.clamped_uniform(5, 10), P, 2.0)


def test_derivatives_match_finite_differences(spline):
    h = 1e-5
    for t in (0.1, 0.77, 1.5):
        out = spline.evaluate(t, 3)
        for k in (1, 2, 3):
            fd = (spline.evaluate(t + h, 3)[:, k - 1] - spline.evaluate(t - h, 3)[:, k - 1]) / (2 * h)
            np.testing.assert_allclose(out[:, k], fd, rtol=1e-6, atol=1e-6)
        np.testing.assert_array_equal(spline.position(t), out[:, 0])
        np.testing.assert_array_equal(spline.jerk(t), out[:, 3])
    times = np.linspace(0.0, 2.0, 7)
    np.testing.assert_array_equal(spline.sample(times, 1)[3], spline.velocity(times[3]))


def test_clamped_ends_interpolate_the_end_control_points(spline):
    np.testing.assert_allclose(spline.position(0.0), spline.control_points[:, 0], atol=1e-15)
    np.testing.assert_allclose(spline.position(2.0), spline.control_points[:, -1], atol=1e-15)
    assert spline.knots.n_ctrl == 10 and spline.degree == 5 and spline.n_coordinates == 4


def test_errors(spline):
    with pytest.raises(ValueError, match="outside"):
        spline.position(2.5)
    with pytest.raises(ValueError, match="outside"):
        spline.position(float("nan"))
    with pytest.raises(ValueError, match="order"):
        spline.evaluate(0.5, 4)
    with pytest.raises(ValueError, match="duration"):
        spline.duration = 0.0
    with pytest.raises(ValueError, match="control points"):
        mcmotion.SplineTrajectory(mcmotion.KnotVector.clamped_uniform(5, 10), np.zeros((2, 9)), 1.0)
    with pytest.raises(ValueError, match="not finite"):
        mcmotion.SplineTrajectory(mcmotion.KnotVector.clamped_uniform(5, 10), np.full((2, 10), np.inf), 1.0)
    with pytest.raises(ValueError):
        mcmotion.KnotVector.clamped(3, [0.5, 1.2])
