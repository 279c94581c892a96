import numpy as np
import pytest
from scipy.linalg import expm

from nl2ltl_ros.planning.dynamics import continuous_matrices, discretize, rollout, sample, start_state


@pytest.mark.parametrize("dt", [0.05, 0.5, 1.7])
def test_zoh_matches_matrix_exponential(dt):
    ac, bc = continuous_matrices()
    m = np.zeros((18, 18))
    m[:12, :12], m[:12, 12:] = ac * dt, bc * dt
    e = expm(m)  # Van Loan: [[A, B], [0, I]]
    a, b = discretize(dt)
    assert np.allclose(a, e[:12, :12]) and np.allclose(b, e[:12, 12:])


def test_rollout_matches_constant_acceleration_closed_form():
    rng = np.random.default_rng(0)
    x0 = rng.normal(size=12)
    u = rng.normal(size=6)
    dt, n = 0.3, 7
    xs = rollout(x0, np.tile(u, (n, 1)), dt)
    t = n * dt
    q = x0[:6] + t * x0[6:] + 0.5 * t * t * u  # analytic solution of q'' = u
    assert np.allclose(xs[-1, :6], q) and np.allclose(xs[-1, 6:], x0[6:] + t * u)


def test_dense_samples_hit_knots_and_stay_in_bezier_hull():
    rng = np.random.default_rng(1)
    dt = 0.5
    inputs = rng.normal(size=(5, 6))
    states = rollout(start_state([1, 2, 3]), inputs, dt)
    times, dense = sample(states, inputs, dt, 8)
    assert dense.shape == (40, 12) and np.allclose(dense[::8], states[:5])
    for k in range(5):  # every sample within the box hull of the three control points
        pts = np.stack([states[k, :6], states[k, :6] + dt / 2 * states[k, 6:], states[k + 1, :6]])
        seg = dense[8 * k : 8 * k + 8, :6]
        assert np.all(seg >= pts.min(0) - 1e-12) and np.all(seg <= pts.max(0) + 1e-12)


def test_start_state_shapes():
    assert start_state([1, 2, 3]).tolist() == [1, 2, 3] + [0] * 9
    with pytest.raises(ValueError):
        start_state([1, 2])
