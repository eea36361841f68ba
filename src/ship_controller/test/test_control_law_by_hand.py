"""One step of the RBF-NN backstepping law against numbers worked out by hand (eqs. (10)-(20)).

One hidden node, psi = pi/2 (so that J(psi)^-1 swaps and negates, and a missing rotation shows),
W0 = [0.5, -0.3, 0.2], K_eta = 0.25, K_c = 15, Gamma = 1, K_omega = 0.02, dt = 0.01.
    eta = (1, 2, pi/2), nu = (0.2, -0.1, 0.05), eta_d = (0.9, 2.1, pi/2 - 0.1),
    eta_d_dot = (0.1, 0.2, 0.05), eta_d_ddot = (0.01, -0.02, 0)
    eta_tilde = (0.1, -0.1, 0.1)
    eta_dot = J nu = (-sin(psi) v, sin(psi) u, r) = (0.1, 0.2, 0.05)              eq. (4)
    eta_c_dot = eta_d_dot - K_eta eta_tilde = (0.075, 0.225, 0.025)               eq. (10)
    e_c = eta_c_dot - eta_dot = (-0.025, 0.025, -0.025)                            eq. (12)
    eta_c_ddot = eta_d_ddot - K_eta (eta_dot - eta_d_dot) = (0.01, -0.02, 0)
    W1 = W0 (1 - dt K_omega) + dt r e^T = (0.4999, -0.29994, 0.19996) + 0.00025 r (-1, 1, -1)   eq. (20)
    tau_eta = W1^T r + K_c e_c = r W1 + (-0.375, 0.375, -0.375)                    eq. (16)
    tau = J^-1 tau_eta = (tau_eta_y, -tau_eta_x, tau_eta_n)
with r = exp(-||X - mu||^2 / 50) at X = [eta_c_ddot, eta_c_dot] (eq. (2), sigma = 5).
"""

import math

import numpy as np

from ship_controller.backstepping import BacksteppingGains, RbfnnBackstepping
from ship_controller.rbf_network import RbfNetwork
from ship_controller.references import ReferenceSample


def test_one_step_of_the_law():
    net = RbfNetwork(1, sigma=5.0, seed=4)
    net.weights[:] = [[0.5, -0.3, 0.2]]
    law = RbfnnBackstepping(net, BacksteppingGains())
    ref = ReferenceSample(
        np.array([0.9, 2.1, math.pi / 2 - 0.1]), np.array([0.1, 0.2, 0.05]), np.array([0.01, -0.02, 0.0])
    )
    out = law.step(np.array([1.0, 2.0, math.pi / 2]), np.array([0.2, -0.1, 0.05]), ref, 0.01, None)

    mu = net.centers[0]
    x = (0.01, -0.02, 0.0, 0.075, 0.225, 0.025)
    r = math.exp(-sum((x[i] - mu[i]) ** 2 for i in range(6)) / 50.0)
    w1 = (0.4999 - 0.00025 * r, -0.29994 + 0.00025 * r, 0.19996 - 0.00025 * r)
    tau_eta = (r * w1[0] - 0.375, r * w1[1] + 0.375, r * w1[2] - 0.375)
    np.testing.assert_allclose(out.eta_error, [0.1, -0.1, 0.1], atol=1e-12)
    np.testing.assert_allclose(out.eta_c_dot, [0.075, 0.225, 0.025], atol=1e-12)
    np.testing.assert_allclose(out.e_c, [-0.025, 0.025, -0.025], atol=1e-12)
    np.testing.assert_allclose(out.eta_c_ddot, [0.01, -0.02, 0.0], atol=1e-12)
    np.testing.assert_allclose(net.weights[0], w1, rtol=0, atol=1e-12)
    np.testing.assert_allclose(out.f_hat, np.array(w1) * r, rtol=0, atol=1e-12)
    np.testing.assert_allclose(out.tau, [tau_eta[1], -tau_eta[0], tau_eta[2]], rtol=0, atol=1e-12)
    assert 0.5 < r < 1.0  # the node is close enough to matter


def test_the_anti_windup_state_enters_as_e_c_minus_zeta():
    # Same step with zeta = (0.01, 0, 0) held in the state: eq. (16) and (20) then use e = e_c - zeta.
    net = RbfNetwork(1, sigma=5.0, seed=4)
    law = RbfnnBackstepping(net, BacksteppingGains(), np.array([25.0, 25.0, 2.8]))
    law.anti_windup.zeta = (0.01, 0.0, 0.0)
    ref = ReferenceSample(np.zeros(3), np.zeros(3), np.zeros(3))
    out = law.step(np.zeros(3), np.zeros(3), ref, 0.01, None)  # first step: zeta not advanced yet
    mu = net.centers[0]
    r = math.exp(-sum(m**2 for m in mu) / 50.0)
    # e_c = 0, e = (-0.01, 0, 0): W1 = dt r e = (-0.0001 r, 0, 0); tau = W1 r + 15 e at psi = 0.
    np.testing.assert_allclose(out.tau, [-0.0001 * r * r - 0.15, 0.0, 0.0], rtol=0, atol=1e-12)


def test_the_force_box_the_outputs_and_the_shortfall_into_zeta_by_hand():
    # psi = 0 (J = I), eta = eta_d = 0, nu = (0.4, 0, 0), eta_d_dot = (0.1, -0.2, 0.3), eta_d_ddot = 0,
    # zero weights, force box +/-1:
    #   eta_dot - eta_d_dot = (0.3, 0.2, -0.3): eta_c_ddot = -K_eta (0.3, 0.2, -0.3) = (-0.075, -0.05, 0.075)
    #   eta_c_dot = eta_d_dot; e_c = eta_c_dot - eta_dot = (-0.3, -0.2, 0.3) = e (zeta = 0)
    #   W1 = dt r e, f_hat = dt r^2 e, tau_raw = (K_c + dt r^2) e, tau = the box of tau_raw = (-1, -1, 1)
    # The next step, with the allocator's limit-caused shortfall s = (0.5, 0, -0.2) for that command:
    #   Delta_tau = (tau - tau_raw) + s, and zeta_i = -(1 - exp(-K_c dt / m_i)) Delta_tau_i / K_c.
    net = RbfNetwork(1, sigma=5.0, seed=4)
    inertia = np.array([25.0, 25.0, 2.8])
    law = RbfnnBackstepping(net, BacksteppingGains(), inertia, np.array([1.0, 1.0, 1.0]))
    ref = ReferenceSample(np.zeros(3), np.array([0.1, -0.2, 0.3]), np.zeros(3))
    eta, nu = np.zeros(3), np.array([0.4, 0.0, 0.0])
    out = law.step(eta, nu, ref, 0.01, None)
    x = (-0.075, -0.05, 0.075, 0.1, -0.2, 0.3)
    r = math.exp(-sum((x[i] - net.centers[0][i]) ** 2 for i in range(6)) / 50.0)
    e = np.array([-0.3, -0.2, 0.3])
    np.testing.assert_allclose(out.eta_c_ddot, x[:3], rtol=0, atol=1e-12)
    np.testing.assert_allclose(out.e_c, e, rtol=0, atol=1e-12)
    np.testing.assert_allclose(out.f_hat, 0.01 * r * r * e, rtol=0, atol=1e-12)
    np.testing.assert_allclose(out.tau_raw, (15.0 + 0.01 * r * r) * e, rtol=0, atol=1e-12)
    np.testing.assert_allclose(out.tau, [-1.0, -1.0, 1.0], rtol=0, atol=0)
    assert math.isclose(out.weight_norm, 0.01 * r * math.sqrt(0.22), rel_tol=1e-12)  # |W1| = dt r |e|
    np.testing.assert_array_equal(out.anti_windup_state, [0.0, 0.0, 0.0])

    shortfall = np.array([0.5, 0.0, -0.2])
    second = law.step(eta, nu, ref, 0.01, shortfall)
    delta = np.array([-1.0, -1.0, 1.0]) - out.tau_raw + shortfall
    zeta = -(1.0 - np.exp(-15.0 * 0.01 / inertia)) * delta / 15.0
    np.testing.assert_allclose(second.anti_windup_state, zeta, rtol=1e-12, atol=0)
