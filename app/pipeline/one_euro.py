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
        self._batch: tuple[np.ndarray, np.ndarray] | None = None
        """The stacked state this filter's state is a row of (see :func:`filter_together`)."""
        self._row = 0

    def reset(self) -> None:
        self._t = self._x = self._dx = self._batch = None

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
        self._t, self._x, self._dx, self._batch = t, x_hat, dx_hat, None
        return x_hat.copy()

    def _restart(self, t: float, x: np.ndarray) -> np.ndarray:
        self._t, self._batch = t, None
        self._x = np.array(x, dtype=np.float64)
        self._dx = np.zeros_like(self._x)
        return self._x.copy()


def filter_together(filters: list[OneEuroFilter], t: float, xs: list[np.ndarray]) -> np.ndarray:
    """``np.array([f(t, x) for f, x in zip(filters, xs)])``, with one array operation per step.

    Every body in a frame pays the filter's dozen small numpy calls, and at six bodies those
    calls, not the arithmetic, are the cost. Filters that are running with the same parameters
    (the recognizer tunes them all alike) are stacked into ``(B, N, 3)`` arrays and stepped
    together; the arithmetic is elementwise, so each body's result is bit for bit what its own
    filter would give. Filters that (re)start, or that a caller tuned differently, step alone.
    When the same filters step together again (the same people in the same order, the usual
    case), their state is already stacked and is used as it is.
    """
    if not filters:
        return np.empty((0, 0, 3))
    if len(filters) == 1:
        return filters[0](t, xs[0])[None]
    if len({id(f) for f in filters}) != len(filters):
        # One filter twice (it must see its own first result): one by one.
        return np.array([f(t, x) for f, x in zip(filters, xs, strict=True)])
    out: list[np.ndarray | None] = [None] * len(filters)
    together: list[int] = []
    first = filters[0]
    params = (first.min_cutoff_hz, first.beta, first.d_cutoff_hz)
    for i, (f, x) in enumerate(zip(filters, xs, strict=True)):
        steady = (
            f._x is not None
            and f._dx is not None
            and f._t is not None
            and f._x.shape == x.shape
            and t - f._t > 0.0
        )
        if steady and (f.min_cutoff_hz, f.beta, f.d_cutoff_hz) == params:
            together.append(i)
        else:
            out[i] = f(t, x)
    if len(together) == 1:
        i = together[0]
        out[i] = filters[i](t, xs[i])
    elif together:
        group = [filters[i] for i in together]
        result = _step_together(group, t, np.array([xs[i] for i in together]), params)
        if len(together) == len(filters):
            return result
        for k, i in enumerate(together):
            out[i] = result[k]
    return np.array(out)


def _step_together(
    group: list[OneEuroFilter], t: float, x: np.ndarray, params: tuple[float, float, float]
) -> np.ndarray:
    """One step of running filters with equal parameters; returns the ``(B, N, 3)`` result."""
    batch = group[0]._batch
    if (
        batch is not None
        and batch[0].shape[0] == len(group)
        and all(f._batch is batch and f._row == k for k, f in enumerate(group))
    ):
        x_prev, dx_prev = batch  # the state these filters left stacked last step
    else:
        x_prev = np.array([f._x for f in group])
        dx_prev = np.array([f._dx for f in group])
    dt = np.array([t - f._t for f in group])[:, None, None]  # type: ignore[operator]
    min_cutoff_hz, beta, d_cutoff_hz = params
    # The same expressions as OneEuroFilter.__call__, broadcast over the first axis.
    dx = (x - x_prev) / dt
    dx_hat = dx_prev + _alpha(d_cutoff_hz, dt) * (dx - dx_prev)  # type: ignore[arg-type]
    # x² + y² + z² added in the order numpy's sum over three elements adds them, without a
    # reduction's set-up cost.
    squares = dx_hat * dx_hat
    speed = np.sqrt(squares[..., 0:1] + squares[..., 1:2] + squares[..., 2:3])
    alpha = _alpha(min_cutoff_hz + beta * speed, dt)  # type: ignore[arg-type]
    x_hat = x_prev + alpha * (x - x_prev)
    fresh = np.isnan(x_hat)
    if fresh.any():
        x_hat = np.where(fresh, x, x_hat)
        dx_hat = np.where(fresh, 0.0, dx_hat)
    stacked = (x_hat, dx_hat)
    for k, f in enumerate(group):
        f._t, f._x, f._dx = t, x_hat[k], dx_hat[k]
        f._batch, f._row = stacked, k
    return x_hat.copy()
