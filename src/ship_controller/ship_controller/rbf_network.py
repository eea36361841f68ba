"""Radial basis function network, paper eqs. (1)-(2) and the weight law (20).

    F(X) = W^T R(X),   r_i(X) = exp(-||X - mu_i||^2 / (2 sigma^2))

with n hidden nodes, centers mu_i drawn uniformly in [-1, 1]^m from a seeded
generator (Table 1), and inputs normalized elementwise, X = X_raw / scale
(section 4.1: "the inputs of the RBFNN are normalized"). W has shape (n, p).
"""

from __future__ import annotations

import numpy as np

from marine_common.finite import all_finite
from ship_controller.config import ControllerConfig


class RbfNetwork:
    """Gaussian RBF network with a weight matrix W (n, p) that starts at zero."""

    # drawn from the seed at construction, never changed: a restore target has them (marine_common.snapshot)
    SNAPSHOT_SKIP = ("centers", "_centers_2k", "_mu_sq_k", "_r")

    def __init__(
        self,
        n_hidden: int = ControllerConfig.hidden_nodes,
        input_scale: np.ndarray = ControllerConfig.input_scale,
        n_outputs: int = 3,
        sigma: float = ControllerConfig.sigma,
        seed: int = ControllerConfig.seed,
    ) -> None:
        input_scale = np.asarray(input_scale, dtype=float)
        if n_hidden < 1 or n_outputs < 1:
            raise ValueError("the network needs at least one hidden node and one output")
        if input_scale.ndim != 1 or not all_finite(input_scale) or np.any(input_scale <= 0.0):
            raise ValueError("input scales must be positive finite numbers")
        if not (np.isfinite(sigma) and sigma > 0.0):
            raise ValueError("sigma must be positive")
        self.n_hidden, self.n_inputs, self.n_outputs = int(n_hidden), input_scale.size, int(n_outputs)
        self.sigma, self.seed = float(sigma), int(seed)
        self.inv_scale = 1.0 / input_scale
        rng = np.random.default_rng(self.seed)
        self.centers = rng.uniform(-1.0, 1.0, size=(self.n_hidden, self.n_inputs))
        # ||z - mu||^2 = ||z||^2 - 2 mu.z + ||mu||^2: keep the mu terms pre-scaled by 1/(2 sigma^2).
        k = 1.0 / (2.0 * self.sigma**2)
        self._k = k
        self._centers_2k = self.centers * (2.0 * k)
        self._mu_sq_k = np.einsum("ij,ij->i", self.centers, self.centers) * k
        # W is stored transposed, (p, n) row-major, so that the weight law updates
        # each output's weights as one contiguous vector; ``weights`` is the (n, p) view.
        self._wt = np.zeros((self.n_outputs, self.n_hidden))
        self._r = np.empty(self.n_hidden)

    def basis(self, x: np.ndarray) -> np.ndarray:
        """R(X) of eq. (2) for the raw input x (m,), shape (n,). Returns an internal buffer."""
        z = x * self.inv_scale
        r = np.dot(self._centers_2k, z, out=self._r)
        r -= self._mu_sq_k
        r -= float(z @ z) * self._k
        return np.exp(r, out=r)

    @property
    def weights(self) -> np.ndarray:
        """W, shape (n, p) (a view: writing to it changes the network)."""
        return self._wt.T

    def output(self, r: np.ndarray) -> np.ndarray:
        """W^T r, eq. (1) without the approximation error; shape (p,)."""
        return self._wt @ r

    def update(
        self, r: np.ndarray, error: np.ndarray, dt: float, gamma: float, k_omega: float, held: tuple[bool, ...] = ()
    ) -> None:
        """One explicit Euler step of eq. (20), W_dot = Gamma (r e^T - K_omega W), Gamma = gamma I,
        K_omega = k_omega I, over ``dt`` seconds. The outputs j with ``held[j]`` true keep their
        weights (neither learn nor forget: a pilot holds that axis)."""
        wt = self._wt
        decay, gain = 1.0 - dt * gamma * k_omega, dt * gamma
        if not any(held):
            wt *= decay
            for j in range(self.n_outputs):
                wt[j] += (gain * float(error[j])) * r
            return
        for j in range(self.n_outputs):
            if not held[j]:
                wt[j] *= decay
                wt[j] += (gain * float(error[j])) * r

    @property
    def weight_norm(self) -> float:
        """Frobenius norm of W."""
        flat = self._wt.ravel()
        return float(np.sqrt(flat @ flat))
