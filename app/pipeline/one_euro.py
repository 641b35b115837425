"""The One Euro filter (Casiez, Roussel and Vogel, CHI 2012), vectorised over a skeleton.

A low-pass filter whose cutoff rises with speed: a still hand is smoothed hard (jitter gone), a
moving hand barely lags. One filter instance holds the state of every joint of one body; the
joint speed used to adapt the cutoff is the norm of its 3D velocity, so the filter treats all
directions alike.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def _alpha(cutoff_hz: np.ndarray | float, dt: np.ndarray | float) -> np.ndarray | float:
    """The smoothing factor ``1 / (1 + tau / dt)``, ``tau = 1 / (2 pi cutoff)``, written as
    ``cutoff / (cutoff + 1 / (2 pi dt))``: two array operations instead of five when the
    cutoff is a per-joint array and ``dt`` one step for all."""
    return cutoff_hz / (cutoff_hz + 1.0 / (2.0 * math.pi * dt))


def _advance(
    x: np.ndarray,
    x_prev: np.ndarray,
    dx_prev: np.ndarray,
    dt: np.ndarray | float,
    params: tuple[float, float, float],
) -> tuple[np.ndarray, np.ndarray]:
    """One filter step of ``(..., N, 3)`` joints: the new ``(x_hat, dx_hat)``.

    ``dt`` is one time step for all, or an array of shape ``(..., 1, 1)``. The same code steps
    one body and a stack of bodies, so both give the same bits. The per-joint speed and cutoff
    are ``(..., N)`` arrays, widened to the three coordinates by a view: numpy multiplies a
    trailing axis of length 1 element by element, several times slower.
    """
    min_cutoff_hz, beta, d_cutoff_hz = params
    diff = x - x_prev
    dx = diff / dt
    dx_hat = dx_prev + _alpha(d_cutoff_hz, dt) * (dx - dx_prev)
    # x² + y² + z² added in the order numpy's sum over three elements adds them, without a
    # reduction's set-up cost.
    squares = dx_hat * dx_hat
    speed = np.sqrt(squares[..., 0] + squares[..., 1] + squares[..., 2])
    joint_dt = dt[..., 0] if isinstance(dt, np.ndarray) else dt
    alpha = _alpha(min_cutoff_hz + beta * speed, joint_dt)
    x_hat = x_prev + alpha[..., None] * diff  # type: ignore[index]
    # Joints that (re)appear start fresh; joints that vanished stay NaN.
    fresh = np.isnan(x_hat)
    if fresh.any():
        x_hat = np.where(fresh, x, x_hat)
        dx_hat = np.where(fresh, 0.0, dx_hat)
    return x_hat, dx_hat


@dataclass(slots=True, eq=False)
class _Stack:
    """The state of filters last stepped together: ``(B, N, 3)`` arrays, row ``k`` being
    ``members[k]``'s. Members read their state from here until one of them steps alone."""

    members: tuple[OneEuroFilter, ...]
    params: tuple[float, float, float]
    t: float
    x: np.ndarray
    dx: np.ndarray


class OneEuroFilter:
    """Filters ``(N, 3)`` joint arrays sampled at increasing times; NaN joints reset their state."""

    def __init__(self, min_cutoff_hz: float = 1.5, beta: float = 10.0, d_cutoff_hz: float = 1.0):
        self._stack: _Stack | None = None
        """When set, this filter's state is a row of the stack (see :func:`filter_together`)."""
        self._params = (min_cutoff_hz, beta, d_cutoff_hz)
        self._t: float | None = None
        self._x: np.ndarray | None = None
        self._dx: np.ndarray | None = None

    @property
    def params(self) -> tuple[float, float, float]:
        """``(min_cutoff_hz, beta, d_cutoff_hz)``."""
        return self._params

    @property
    def min_cutoff_hz(self) -> float:
        return self._params[0]

    @min_cutoff_hz.setter
    def min_cutoff_hz(self, value: float) -> None:
        self._retune((value, self._params[1], self._params[2]))

    @property
    def beta(self) -> float:
        return self._params[1]

    @beta.setter
    def beta(self, value: float) -> None:
        self._retune((self._params[0], value, self._params[2]))

    @property
    def d_cutoff_hz(self) -> float:
        return self._params[2]

    @d_cutoff_hz.setter
    def d_cutoff_hz(self, value: float) -> None:
        self._retune((self._params[0], self._params[1], value))

    def _retune(self, params: tuple[float, float, float]) -> None:
        """New parameters; a filter tuned apart from its stack steps on its own from now on."""
        if params != self._params:
            self._unstack()
            self._params = params

    def value(self) -> np.ndarray | None:
        """A copy of the last filtered joints (``None`` before the first sample)."""
        self._unstack()
        return None if self._x is None else self._x.copy()

    def reset(self) -> None:
        self._unstack()
        self._t = self._x = self._dx = None

    def __call__(self, t: float, x: np.ndarray) -> np.ndarray:
        """The filtered joints at time ``t`` (a new array; the input is not modified)."""
        self._unstack()
        if self._x is None or self._t is None or self._dx is None or self._x.shape != x.shape:
            return self._restart(t, x)
        dt = t - self._t
        if not dt > 0.0:
            return self._x.copy()
        x_hat, dx_hat = _advance(x, self._x, self._dx, dt, self.params)
        self._t, self._x, self._dx = t, x_hat, dx_hat
        return x_hat.copy()

    def _restart(self, t: float, x: np.ndarray) -> np.ndarray:
        self._t = t
        self._x = np.array(x, dtype=np.float64)
        self._dx = np.zeros_like(self._x)
        return self._x.copy()

    def _unstack(self) -> None:
        """Gives every member of this filter's stack its own state back (it steps alone now)."""
        stack = self._stack
        if stack is None:
            return
        for k, member in enumerate(stack.members):
            member._t, member._x, member._dx = stack.t, stack.x[k], stack.dx[k]
            member._stack = None


def filter_together(filters: list[OneEuroFilter], t: float, xs: list[np.ndarray]) -> np.ndarray:
    """``np.array([f(t, x) for f, x in zip(filters, xs)])``, with one array operation per step.

    Every body in a frame pays the filter's dozen small numpy calls, and at six bodies those
    calls, not the arithmetic, are the cost. Filters that are running with the same parameters
    (the recognizer tunes them all alike) are stacked into ``(B, N, 3)`` arrays and stepped
    together; the arithmetic is elementwise, so each body's result is bit for bit what its own
    filter would give. Filters that (re)start, or that a caller tuned differently, step alone.
    When the same filters step together again (the same people in the same order, the usual
    case), their stacked state is used as it is, and nothing is checked filter by filter.
    """
    if not filters:
        return np.empty((0, 0, 3))
    if len(filters) == 1:
        return filters[0](t, xs[0])[None]
    stack = filters[0]._stack
    if (
        stack is not None
        and t > stack.t
        and stack.members == tuple(filters)  # retuning a member unstacks it
    ):
        x = np.array(xs)
        if x.shape == stack.x.shape:
            return _step(stack, t, x, t - stack.t)
    if len({id(f) for f in filters}) != len(filters):
        # One filter twice (it must see its own first result): one by one.
        return np.array([f(t, x) for f, x in zip(filters, xs, strict=True)])
    out: list[np.ndarray | None] = [None] * len(filters)
    together: list[int] = []
    params = filters[0].params
    for f in filters:
        f._unstack()
    for i, (f, x) in enumerate(zip(filters, xs, strict=True)):
        steady = (
            f._x is not None
            and f._dx is not None
            and f._t is not None
            and f._x.shape == x.shape
            and t - f._t > 0.0
        )
        if steady and f.params == params:
            together.append(i)
        else:
            out[i] = f(t, x)
    if len(together) == 1:
        i = together[0]
        out[i] = filters[i](t, xs[i])
    elif together:
        group = [filters[i] for i in together]
        result = _stack_and_step(group, t, np.array([xs[i] for i in together]), params)
        if len(together) == len(filters):
            return result
        for k, i in enumerate(together):
            out[i] = result[k]
    return np.array(out)


def _stack_and_step(
    group: list[OneEuroFilter], t: float, x: np.ndarray, params: tuple[float, float, float]
) -> np.ndarray:
    """Stacks running filters with equal parameters and steps them together."""
    x_prev = np.array([f._x for f in group])
    dx_prev = np.array([f._dx for f in group])
    dt = np.array([t - f._t for f in group])[:, None, None]  # type: ignore[operator]
    stack = _Stack(tuple(group), params, t, x_prev, dx_prev)
    for f in group:
        f._stack = stack
    return _step(stack, t, x, dt)


def _step(stack: _Stack, t: float, x: np.ndarray, dt: np.ndarray | float) -> np.ndarray:
    """One step of the stacked filters (``dt`` one time step for all, or one per member)."""
    x_hat, dx_hat = _advance(x, stack.x, stack.dx, dt, stack.params)
    stack.t, stack.x, stack.dx = t, x_hat, dx_hat
    return x_hat.copy()
