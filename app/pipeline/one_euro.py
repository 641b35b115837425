"""The One Euro filter (Casiez, Roussel and Vogel, CHI 2012), vectorised over a skeleton.

A low-pass filter whose cutoff rises with speed: a still hand is smoothed hard (jitter gone), a
moving hand barely lags. One filter instance holds the state of every joint of one body; the
joint speed used to adapt the cutoff is the norm of its 3D velocity, so the filter treats all
directions alike.
"""

from __future__ import annotations

import math

import numpy as np


def _alpha(cutoff_hz: np.ndarray | float, dt: float) -> np.ndarray | float:
    tau = 1.0 / (2.0 * math.pi * cutoff_hz)
    return 1.0 / (1.0 + tau / dt)


class OneEuroFilter:
    """Filters ``(N, 3)`` joint arrays sampled at increasing times; NaN joints reset their state."""

    def __init__(self, min_cutoff_hz: float = 1.5, beta: float = 10.0, d_cutoff_hz: float = 1.0):
        self.min_cutoff_hz = min_cutoff_hz
        self.beta = beta
        self.d_cutoff_hz = d_cutoff_hz
        self._t: float | None = None
        self._x: np.ndarray | None = None
        self._dx: np.ndarray | None = None

    def reset(self) -> None:
        self._t = self._x = self._dx = None

    def __call__(self, t: float, x: np.ndarray) -> np.ndarray:
        """The filtered joints at time ``t`` (a new array; the input is not modified)."""
        if self._x is None or self._t is None or self._dx is None or self._x.shape != x.shape:
            return self._restart(t, x)
        dt = t - self._t
        if not dt > 0.0:
            return self._x.copy()
        x_prev, dx_prev = self._x, self._dx
        dx = (x - x_prev) / dt
        dx_hat = dx_prev + _alpha(self.d_cutoff_hz, dt) * (dx - dx_prev)
        speed = np.sqrt((dx_hat * dx_hat).sum(axis=1, keepdims=True))
        alpha = _alpha(self.min_cutoff_hz + self.beta * speed, dt)
        x_hat = x_prev + alpha * (x - x_prev)
        # Joints that (re)appear start fresh; joints that vanished stay NaN.
        fresh = np.isnan(x_hat)
        if fresh.any():
            x_hat = np.where(fresh, x, x_hat)
            dx_hat = np.where(fresh, 0.0, dx_hat)
        self._t, self._x, self._dx = t, x_hat, dx_hat
        return x_hat.copy()

    def _restart(self, t: float, x: np.ndarray) -> np.ndarray:
        self._t = t
        self._x = np.array(x, dtype=np.float64)
        self._dx = np.zeros_like(self._x)
        return self._x.copy()
