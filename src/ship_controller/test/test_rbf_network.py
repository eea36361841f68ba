import numpy as np
import pytest

from ship_controller.rbf_network import RbfNetwork


def test_basis_is_eq2():
    net = RbfNetwork(50, input_scale=np.array([2.0, 1.0, 1.0, 1.0, 0.5, 1.0]), sigma=5.0, seed=3)
    x = np.array([0.3, -0.2, 0.1, 0.5, 0.05, -0.4])
    z = x / np.array([2.0, 1.0, 1.0, 1.0, 0.5, 1.0])
    expected = np.exp(-np.sum((z - net.centers) ** 2, axis=1) / (2 * 5.0**2))
    np.testing.assert_allclose(net.basis(x), expected, rtol=1e-12)
    assert np.all(np.abs(net.centers) <= 1.0)
    assert net.weights.shape == (50, 3) and not net.weights.any()


def test_seeded_centers():
    a, b, c = RbfNetwork(20, seed=1), RbfNetwork(20, seed=1), RbfNetwork(20, seed=2)
    np.testing.assert_array_equal(a.centers, b.centers)
    assert not np.array_equal(a.centers, c.centers)


def test_weight_law_is_eq20():
    net = RbfNetwork(10, seed=0)
    net.weights[:] = np.arange(30.0).reshape(10, 3) * 0.01
    w0 = net.weights.copy()
    r = net.basis(np.full(6, 0.2)).copy()
    e = np.array([0.1, -0.2, 0.05])
    net.update(r, e, dt=0.01, gamma=2.0, k_omega=0.02)
    np.testing.assert_allclose(net.weights, w0 + 0.01 * 2.0 * (np.outer(r, e) - 0.02 * w0), rtol=1e-12)
    w = net.weights.tolist()
    by_hand = [sum(w[i][j] * float(r[i]) for i in range(10)) for j in range(3)]  # eq. (1): F_j = sum_i W_ij r_i
    np.testing.assert_allclose(net.output(r), by_hand, rtol=1e-12)
    assert abs(by_hand[0]) > 1e-3


@pytest.mark.parametrize("kwargs", [{"n_hidden": 0}, {"sigma": -1.0}, {"input_scale": [1.0, 0.0, 1, 1, 1, 1]}])
def test_invalid_network(kwargs):
    with pytest.raises(ValueError):
        RbfNetwork(**kwargs)


def test_defaults_are_table_1():
    net = RbfNetwork()
    assert (net.n_hidden, net.n_inputs, net.n_outputs, net.sigma, net.seed) == (1000, 6, 3, 5.0, 0)
    np.testing.assert_array_equal(net.centers, np.random.default_rng(0).uniform(-1.0, 1.0, size=(1000, 6)))


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"n_hidden": 0}, "the network needs at least one hidden node and one output"),
        ({"n_outputs": 0}, "the network needs at least one hidden node and one output"),
        ({"sigma": 0.0}, "sigma must be positive"),
        ({"sigma": float("inf")}, "sigma must be positive"),
        ({"input_scale": [1.0, float("nan"), 1, 1, 1, 1]}, "input scales must be positive finite numbers"),
        ({"input_scale": [[1.0] * 6]}, "input scales must be positive finite numbers"),
    ],
)
def test_invalid_network_says_why(kwargs, message):
    with pytest.raises(ValueError, match=f"^{message}$"):
        RbfNetwork(**kwargs)


def test_smallest_valid_network():
    net = RbfNetwork(1, input_scale=[2.0], n_outputs=1, sigma=0.5)
    r = net.basis(np.array([2.0 * net.centers[0, 0]]))  # on the center: r = 1
    assert r.shape == (1,) and r[0] == pytest.approx(1.0)
    assert net.output(r).shape == (1,)
