"""Fixed-step classical Runge-Kutta (RK4)."""

from __future__ import annotations

from collections.abc import Callable, Sequence

State = Sequence[float]


def rk4_step(f: Callable[[float, State], State], t: float, x: State, dt: float) -> list[float]:
    """One RK4 step of x_dot = f(t, x) from t to t + dt (fourth order, error O(dt^5) per step).

    States are sequences of floats: on the plant's six, Python's arithmetic costs about two
    thirds of numpy's small-array operations, with the same IEEE results in the same order.
    """
    h = 0.5 * dt
    k1 = f(t, x)
    k2 = f(t + h, [a + h * b for a, b in zip(x, k1, strict=True)])
    k3 = f(t + h, [a + h * b for a, b in zip(x, k2, strict=True)])
    k4 = f(t + dt, [a + dt * b for a, b in zip(x, k3, strict=True)])
    w = dt / 6.0
    return [a + w * (b1 + 2.0 * b2 + 2.0 * b3 + b4) for a, b1, b2, b3, b4 in zip(x, k1, k2, k3, k4, strict=True)]
