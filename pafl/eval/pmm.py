"""Point-mass-model (PMM) lower bound on the flight time through a case's waypoints.

The model (after Teissing, Novosad, Penicka, Saska, "Real-time planning of minimum-time trajectories
for agile UAV flight", RA-L 2024): a point mass ``p'' = u + g_w`` with ``g_w = (0, 0, -g)`` and the
thrust acceleration bounded in norm, ``||u|| <= a_max`` (so ``||p'' - g_w|| <= a_max``). It starts at
the first point with velocity ``v0``, must pass every following point in order (at free times, with
free velocity) and ends at the last one with free velocity. Rotational dynamics, motor lag and drag
only slow a quadrotor down, so the PMM optimum bounds its flight time from below. (Their planner
finds a near-optimal *feasible* PMM trajectory, which approaches the optimum from above; this module
relaxes the problem instead, so that it stays below.)

How the bound is computed. The route is split into legs between consecutive points; with the
velocity ``v_k`` at every inner point fixed, the legs are independent, and the PMM optimum is the
minimum over those velocities of the sum of leg times. Each leg time is replaced by a quantity that
is never larger (a relaxation of that leg), namely the largest of

* ``ball``: the exact minimum time with the leg's end velocity left free. From rest or any ``v0``,
  the positions reachable at time T form the ball of radius ``a_max T^2 / 2`` around
  ``p0 + v0 T + g_w T^2 / 2`` (a constant thrust direction reaches its surface), so the time is the
  first root of a quartic. The same bound run backwards in time (start velocity free) also applies.
* ``velocity``: the thrust impulse must supply the velocity change, ``||v1 - v0 - g_w T|| <= a_max T``.
* ``axes``: the per-axis bang-bang minimum time of the projected double integrator, slowest axis
  (the "synchronise to the slowest axis" step). Along a unit axis e the projected thrust-plus-gravity
  acceleration lies in ``[-a_max - g e_z, a_max - g e_z]``: the whole ball fits in that slab, so each
  axis is a relaxation (this is where gravity enters per axis: up along z only ``a_max - g``, down
  ``a_max + g``). Any axis is valid; used are the world axes and, for this leg and its neighbours,
  the frame along the leg (along it, horizontal across it, their cross product). More directions
  tighten the bound a little more (under 1 % on Racing MW) at a cost in time.

The last leg (free end velocity) uses ``ball``, its exact time. The inner velocities are optimised
jointly: a dynamic programme along the chain of legs over a coarse set per point (rest, 4 speeds
along 27 directions), then a local search of the same kind with halving steps (see :func:`_refine`).
Deterministic; about 0.3 s for 9 points.

Is it a strict lower bound? For one segment (two points) the result is the exact PMM optimum with
the full norm bound: ``sqrt(2 d / sqrt(a_max^2 - g^2))`` horizontally from rest, ``sqrt(2 d /
(a_max - g))`` straight up. With waypoints, each relaxed leg time is a true lower bound of that leg,
so the global minimum over the waypoint velocities of their sum is a true lower bound of the PMM
optimum. The search is local; from random starts it reached the same value to within 2e-5
(relative) on Racing MW and random tracks, so it may sit about that much above the global minimum.
The relaxation is not tight through sharp turns (the norm couples what it treats separately): for
Racing MW (planner quad) it gives 5.91 s, while the best PMM-feasible leg durations found by a convex
feasibility check (outside this module) take 6.45 s: the PMM optimum lies in between. What the
bound leaves out: a flight counts a waypoint within ``waypoint_radius`` (it may cut up to that much
per point, where the bound passes each point exactly), the evaluation may start away from the
nominal start, and obstacles are ignored (which only lowers the bound).

Walls. In a walled world the straight line may pass through a wall, and the bound says nothing of the doors a
flight must take. :func:`pmm_bound_through_doorways` bounds the same point mass through the doorways of every
room route the map names (``rooms``, ``doorways`` in the map file), by a relaxation whose minimum over the
crossing points is certified (a convex problem): a true lower bound of every collision-free flight, in
milliseconds, though blind to the speed a turn costs.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import torch

from pafl.dynamics.base import GRAVITY

if TYPE_CHECKING:
    from pafl.dynamics.base import QuadParams
    from pafl.worlds.world import Case, World

_OFFSETS = np.array([(i, j, k) for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1)], dtype=float)  # (27, 3)
_COARSE_SPEEDS = (0.25, 0.5, 0.75, 1.0)  # fractions of the top speed tried by the coarse search
_STEP0 = 0.125  # first search step, as a fraction of sqrt(a_max * median leg length) (a speed), m/s
_MIN_STEP = 3e-3  # m/s, the search stops below this step


@dataclass(frozen=True)
class PMMResult:
    """The bound and what produced it.

    Attributes:
        time: the bound, s. leg_times: ``(K-1,)`` relaxed time of each leg, s.
        velocities: ``(K, 3)`` m/s at each point (the last one is the free end's, not optimised: NaN).
    """

    time: float
    leg_times: np.ndarray
    velocities: np.ndarray


def pmm_min_time(points: Sequence, a_max: float, v0: Sequence[float] = (0.0, 0.0, 0.0), g: float = GRAVITY) -> float:
    """PMM lower bound on the time from ``points[0]`` through ``points[1:-1]`` in order to ``points[-1]``.

    Args:
        points: ``(K, 3)`` m, K >= 2: start, waypoints, goal.
        a_max: bound on the thrust acceleration norm, m/s^2; must exceed ``g``.
        v0: ``(3,)`` start velocity, m/s. g: gravity, m/s^2.

    Returns:
        Seconds (see the module docstring for how strict a bound it is).
    """
    return pmm_solve(points, a_max, v0, g).time


def pmm_bound_for_case(world: World, case: Case, quad: QuadParams) -> float:
    """The bound for start -> waypoints -> goal at the quad's ``a_max``, from rest (``world`` is unused
    beyond naming errors: the bound ignores obstacles and takes the straight polyline)."""
    points = [case.start, *case.waypoints, case.goal]
    _check_hover(world, case, quad)
    return pmm_min_time(points, quad.a_max)


def case_bounds(world: World, quad: QuadParams) -> torch.Tensor:
    """``(C,)`` s: :func:`pmm_bound_for_case` of every case of ``world`` (a drawn world's bank: every test case)."""
    return torch.tensor([pmm_bound_for_case(world, c, quad) for c in world.cases])


def _check_hover(world: World, case: Case, quad: QuadParams) -> None:
    if quad.a_max <= GRAVITY:
        raise ValueError(f"{world.name}/{case.name}: quad '{quad.name}' cannot hover (a_max {quad.a_max:.2f} m/s^2)")


@dataclass(frozen=True)
class RouteBound:
    """The bound along one room route.

    Attributes:
        doorways: the doorways crossed, in order. time: the bound, s.
        length_m: a certified lower bound on the horizontal length of any path through them, m.
        crossings_xy: ``(n, 2)`` m, where the shortest horizontal path crosses each doorway (and waypoint).
    """

    doorways: tuple[str, ...]
    time: float
    length_m: float
    crossings_xy: np.ndarray


def pmm_bound_through_doorways(world: World, case: Case, quad: QuadParams, margin: float, target_radius: float = 0.0,
                               start_spread: float = 0.0) -> list[RouteBound]:
    """The PMM bound of ``case`` that sees the walls: per simple room route, fastest first.

    Why it is a lower bound. In a world with ``rooms`` and ``doorways`` (Office) every collision-free flight
    crosses, between consecutive targets, the doorways of one simple room route in order (:meth:`World.routes`),
    each where its centre keeps ``margin`` from the jambs, sill and lintel (:meth:`Doorway.region`). Take such a
    flight of the point mass (``p'' = u + g_w``, ``||u|| <= a``) from rest, of duration T, and its gravity-free
    image ``q(t) = p(t) - g_w t^2 / 2``: ``q'' = u``, ``q'(0) = 0``, so ``||q'(t)|| <= a t`` and q's length is
    at most ``a T^2 / 2``. q has p's horizontal track, whose length is at least ``L``, the shortest horizontal
    polyline from the start through each doorway's horizontal footprint in order to the goal's disc (every
    other constraint dropped: a relaxation). Its height rises by ``dz + g T^2 / 2`` (``dz`` = end height minus
    start height); and a curve is at least as long as the hypotenuse of its horizontal length and its net rise
    (the triangle inequality on the integral of the 2-vector (horizontal speed, vertical speed)). So::

        a T^2 / 2 >= sqrt(L^2 + (dz + g T^2 / 2)^2),

    a second-order cone in ``(dz, T^2)``: for fixed dz its least ``T^2`` is the positive root of a quadratic
    (:func:`_least_time`), a convex function of dz, least at ``dz = -g L / a`` (falling freely), so over dz's
    interval (the goal's ``target_radius`` and the start's ``start_spread`` each way) the least is at the
    clipped point. The bound is that least T, minimised over the routes. ``L`` comes from a convex problem (a sum
    of distances over boxes) solved by projected gradient descent and certified from below by the convexity
    inequality ``f(y) >= f(x) + s.(y - x)`` over the boxes (:func:`_shortest_track`), so no local search can
    leave it above the optimum. In a straight corridor whose doorway spans the line (``target_radius`` and
    ``start_spread`` 0) it is exactly the straight-line bound ``sqrt(2 d / sqrt(a^2 - g^2))``.

    What it leaves out (each only lowers it): turning (the speed a corner costs: the bound lets the vehicle keep
    ``||q'|| = a t`` round it), the doorways' heights, furniture. A waypoint without a gate counts within the
    square of half-size ``target_radius`` about it (its disc's bounding square), the goal within its disc; the
    start may lie anywhere in the cube of half-size ``start_spread`` (the evaluation's ``env.start_spread``),
    from rest. Without rooms: one route with no doorways (the straight line to the goal's disc).
    """
    _check_hover(world, case, quad)
    stops = [case.start, *case.targets]
    if not world.rooms:
        legs = [[()] for _ in stops[1:]]
    else:
        rooms = [world.room_of(p) for p in stops]
        if any(r is None for r in rooms):
            raise ValueError(f"{world.name}/{case.name}: a start, waypoint or goal lies in no room")
        legs = [world.routes(a.name, b.name) for a, b in zip(rooms, rooms[1:])]
    square = lambda p, r: (np.subtract(p[:2], r), np.add(p[:2], r))  # noqa: E731
    a, r = float(quad.a_max), float(target_radius)
    dz = float(case.goal[2] - case.start[2])
    out = []
    for combo in itertools.product(*legs):
        boxes, doors = [square(case.start, start_spread)], []
        for k, route in enumerate(combo):
            for d in route:
                lo, hi = d.region(margin)
                boxes.append((np.array(lo[:2]), np.array(hi[:2])))
                doors.append(d.name)
            if k + 1 < len(combo):  # an inner target: its gate's point, or the square round it
                gated = case.target_gates[k] is not None
                boxes.append(square(case.targets[k], 0.0 if gated else r))
        length, pts = _shortest_track(np.array([b[0] for b in boxes]), np.array([b[1] for b in boxes]),
                                      np.asarray(case.goal[:2], dtype=float), r)
        time = math.sqrt(_least_time(length, (dz - r - start_spread, dz + r + start_spread), a))
        out.append(RouteBound(tuple(doors), time, length, pts[1:]))
    return sorted(out, key=lambda b: b.time)


def doorway_bound_for_case(world: World, case: Case, quad: QuadParams, margin: float, target_radius: float = 0.0,
                           start_spread: float = 0.0) -> float | None:
    """s: the fastest route's :func:`pmm_bound_through_doorways` (None: the map names no doorways). With the
    defaults it bounds the case as :func:`pmm_bound_for_case` does (from its start to its goal exactly), and is
    never below that straight-line bound on a level case without waypoints."""
    if not world.doorways:
        return None
    return pmm_bound_through_doorways(world, case, quad, margin, target_radius, start_spread)[0].time


def _least_time(length: float, dz: tuple[float, float], a: float, g: float = GRAVITY) -> float:
    """s^2: the least ``tau = T^2`` with ``a tau / 2 >= sqrt(L^2 + (dz + g tau / 2)^2)`` over dz in ``[lo, hi]``.

    For fixed dz the condition is ``c tau^2 - g dz tau - (L^2 + dz^2) >= 0`` with ``c = (a^2 - g^2) / 4``; its
    positive root is convex in dz, with its minimum ``2 L / a`` at ``dz = -g L / a``.
    """
    z = min(max(-g * length / a, dz[0]), dz[1])
    c4 = a * a - g * g
    return 2.0 * (g * z + math.sqrt((g * z) ** 2 + c4 * (length * length + z * z))) / c4


def _track_length(x: np.ndarray, goal: np.ndarray, r: float) -> tuple[float, np.ndarray]:
    """Length of the polyline through ``x`` ``(n, 2)`` then to the disc ``(goal, r)``, and a subgradient ``(n, 2)``."""
    d = np.diff(x, axis=0)
    n = np.linalg.norm(d, axis=1)
    u = d / np.where(n > 0, n, 1.0)[:, None]  # a zero-length step's subgradient: 0
    grad = np.zeros_like(x)
    grad[1:] += u
    grad[:-1] -= u
    e = goal - x[-1]
    ne = float(np.linalg.norm(e))
    if ne > r:
        grad[-1] -= e / ne
    return float(n.sum()) + max(ne - r, 0.0), grad


def _shortest_track(lo: np.ndarray, hi: np.ndarray, goal: np.ndarray, r: float,
                    tol: float = 1e-9) -> tuple[float, np.ndarray]:
    """A lower bound (m) on the shortest polyline through one point per box ``lo..hi`` ``(n, 2)`` in order, then to
    the disc ``(goal, r)``; and the near-shortest points ``(n, 2)``.

    The length is convex in the points (a sum of norms and a distance to a convex set), so at the points ``x``
    that projected gradient descent stops at, with subgradient ``s``, every ``y`` in the boxes has
    ``f(y) >= f(x) + sum min(s (lo - x), s (hi - x))``: that right-hand side is returned, never above the optimum.
    """
    x = 0.5 * (lo + hi)
    f, grad = _track_length(x, goal, r)
    step = 1.0
    for _ in range(20000):
        y = np.clip(x - step * grad, lo, hi)
        fy, gy = _track_length(y, goal, r)
        if fy < f:
            x, f, grad, step = y, fy, gy, 1.5 * step
        else:
            step *= 0.5
        if step < tol:
            break
    return max(f + float(np.minimum(grad * (lo - x), grad * (hi - x)).sum()), 0.0), x


def pmm_solve(points: Sequence, a_max: float, v0: Sequence[float] = (0.0, 0.0, 0.0),
              g: float = GRAVITY) -> PMMResult:
    """:func:`pmm_min_time` with the leg times and the waypoint velocities found."""
    p = np.asarray(points, dtype=float)
    v = np.asarray(v0, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) < 2 or v.shape != (3,):
        raise ValueError(f"pmm: points must be (K>=2, 3) and v0 (3,), got {p.shape} and {v.shape}")
    if not (np.isfinite(p).all() and np.isfinite(v).all()):
        raise ValueError("pmm: points and v0 must be finite")
    if not a_max > g >= 0:
        raise ValueError(f"pmm: need a_max > g >= 0 (got a_max {a_max}, g {g})")
    legs = _Legs(p, float(a_max), float(g))
    vel = np.zeros_like(p)
    vel[0] = v
    if len(p) > 2:
        vel = _dp(legs, vel, _coarse_candidates(p, float(a_max), float(g)))[0]
        vel = _refine(legs, vel)
    times = _leg_times(legs, vel)
    vel[-1] = np.nan
    return PMMResult(float(times.sum()), times, vel)


# ---------------------------------------------------------------------- relaxed leg times
class _Legs:
    """Relaxed minimum times of the legs ``points[k] -> points[k+1]`` for batches of boundary velocities."""

    def __init__(self, p: np.ndarray, a: float, g: float):
        self.delta = p[1:] - p[:-1]  # (K-1, 3)
        self.a, self.g = a, g
        frames = [_leg_frame(d) for d in self.delta]
        self.axes = [np.concatenate([np.eye(3), *frames[max(k - 1, 0):k + 2]]) for k in range(len(frames))]  # (<=12, 3)

    def time(self, k: int, v_start: np.ndarray, v_end: np.ndarray | None) -> np.ndarray:
        """Leg k for ``(M, 3)`` start and ``(M', 3)`` end velocities -> ``(M, M')`` s (``None``: free end, ``(M,)``)."""
        d, a, g = self.delta[k], self.a, self.g
        t = _free_end_time(d, v_start, a, g)
        if v_end is None:
            return t
        t = np.maximum(t[:, None], _free_end_time(-d, -v_end, a, g)[None, :])
        t = np.maximum(t, _velocity_time(v_end[None] - v_start[:, None], a, g))
        e = self.axes[k]
        u0, u1 = (v_start @ e.T)[:, None], (v_end @ e.T)[None]
        t_axes = _bang_bang_time(e @ d, u0, u1, a - g * e[:, 2], -a - g * e[:, 2])  # (M, M', axes)
        return np.maximum(t, t_axes.max(axis=-1))


def _leg_frame(d: np.ndarray) -> np.ndarray:
    """``(3, 3)`` orthonormal rows: along d, horizontal across it, and their cross product."""
    n = np.linalg.norm(d)
    e1 = d / n if n > 0 else np.array([1.0, 0.0, 0.0])
    e2 = np.cross([0.0, 0.0, 1.0], e1)
    e2 = e2 / np.linalg.norm(e2) if np.linalg.norm(e2) > 1e-9 else np.array([0.0, 1.0, 0.0])
    return np.stack((e1, e2, np.cross(e1, e2)))


def _free_end_time(d: np.ndarray, v0: np.ndarray, a: float, g: float) -> np.ndarray:
    """Exact PMM time over displacement ``d`` (3,) from velocity ``v0`` (N, 3), end velocity free -> (N,).

    First root of ``q(T) = a^2 T^4 / 4 - ||d - v0 T + g T^2 z / 2||^2`` (q(0) < 0), from the eigenvalues
    of the companion matrices; a root counts if q is non-negative at its real part (this keeps real
    double roots that rounding split into a close complex pair).
    """
    v0 = np.atleast_2d(v0)
    dd = float(d @ d)
    if dd < 1e-24:
        return np.zeros(len(v0))
    c4 = 0.25 * (a * a - g * g)
    coef = np.stack(np.broadcast_arrays(g * v0[:, 2], -((v0 * v0).sum(1) + g * d[2]), 2.0 * v0 @ d, -dd), 1) / c4
    comp = np.zeros((len(v0), 4, 4))
    comp[:, 0, :] = -coef
    comp[:, 1, 0] = comp[:, 2, 1] = comp[:, 3, 2] = 1.0
    re = np.linalg.eigvals(comp).real  # (N, 4)
    q = ((re + coef[:, :1]) * re + coef[:, 1:2]) * re + coef[:, 2:3]
    q = q * re + coef[:, 3:4]  # q(re) / c4, monic
    ok = (re > 0) & (q >= -1e-9 * dd / c4)
    return np.where(ok, re, np.inf).min(axis=1)


def _velocity_time(dv: np.ndarray, a: float, g: float) -> np.ndarray:
    """Least T with ``||dv + g T z|| <= a T`` (thrust impulse supplies the velocity change), ``(..., 3)`` -> (...)."""
    c = a * a - g * g
    return (g * dv[..., 2] + np.sqrt((g * dv[..., 2]) ** 2 + c * (dv * dv).sum(-1))) / c


def _bang_bang_time(d: np.ndarray, u0: np.ndarray, u1: np.ndarray, ap: np.ndarray, am: np.ndarray) -> np.ndarray:
    """Minimum time of ``x'' in [am, ap]`` (am < 0 < ap) from ``(0, u0)`` to ``(d, u1)``, elementwise.

    Full ``a1`` up to the switch velocity ``vs``, then full ``a2``, with ``vs^2 = (2 d a1 a2 + u0^2 a2 -
    u1^2 a1) / (a2 - a1)``. It is (+, -) when ``d`` is at least the distance of changing ``u0`` into
    ``u1`` at full acceleration (``ap`` speeding up, ``am`` slowing down), else (-, +).
    """
    plus_first = d >= (u1 * u1 - u0 * u0) / (2.0 * np.where(u1 >= u0, ap, am))
    a1, a2 = np.where(plus_first, ap, am), np.where(plus_first, am, ap)
    vs = np.sqrt(np.maximum((2.0 * d * a1 * a2 + u0 * u0 * a2 - u1 * u1 * a1) / (a2 - a1), 0.0))
    vs = np.where(plus_first, vs, -vs)
    return np.maximum((vs - u0) / a1, 0.0) + np.maximum((u1 - vs) / a2, 0.0)


# ---------------------------------------------------------------------- waypoint velocities
def _coarse_candidates(p: np.ndarray, a: float, g: float) -> np.ndarray:
    """``(K-2, M, 3)`` velocities to try at each inner point: rest, and 4 speeds up to what full
    horizontal thrust reaches over the median leg, along the 26 directions of ``{-1, 0, 1}^3`` and the
    bisector of the point's two legs."""
    top = math.sqrt(2.0 * math.sqrt(a * a - g * g) * float(np.median(np.linalg.norm(p[1:] - p[:-1], axis=1))))
    dirs = _OFFSETS[np.any(_OFFSETS != 0, axis=1)]
    dirs = dirs / np.linalg.norm(dirs, axis=1, keepdims=True)
    out = []
    for k in range(1, len(p) - 1):
        d0, d1 = p[k] - p[k - 1], p[k + 1] - p[k]
        b = d0 / max(np.linalg.norm(d0), 1e-9) + d1 / max(np.linalg.norm(d1), 1e-9)
        b = b / np.linalg.norm(b) if np.linalg.norm(b) > 1e-9 else dirs[0]
        unit = np.concatenate((dirs, b[None]))
        out.append(np.concatenate([np.zeros((1, 3))] + [s * top * unit for s in _COARSE_SPEEDS]))
    return np.stack(out)


def _dp(legs: _Legs, vel: np.ndarray, cand: np.ndarray) -> tuple[np.ndarray, float]:
    """Best choice of ``cand[k-1]`` (``(K-2, M, 3)``) as velocity of each inner point k, all points at
    once, by dynamic programming along the chain of legs; ``vel`` ``(K, 3)`` gives the start's."""
    n = len(legs.delta)
    cost = legs.time(0, vel[:1], cand[0])[0]  # (M,) best time up to point 1
    back = []
    for k in range(1, n - 1):
        c = cost[:, None] + legs.time(k, cand[k - 1], cand[k])
        back.append(c.argmin(axis=0))
        cost = c.min(axis=0)
    cost = cost + legs.time(n - 1, cand[-1], None)
    j = int(cost.argmin())
    out, total = vel.copy(), float(cost[j])
    for k in range(n - 1, 0, -1):  # point k takes cand[k-1][j]
        out[k] = cand[k - 1, j]
        if k > 1:
            j = int(back[k - 2][j])
    return out, total


def _refine(legs: _Legs, vel: np.ndarray) -> np.ndarray:
    """Local search from ``vel`` ``(K, 3)``: each round every inner point may move by ``step`` times one
    of 27 offsets, chosen for all points jointly by :func:`_dp` (so coupled moves of neighbours are
    found). Rounds alternate between the grid ``{-1, 0, 1}^3`` and that grid turned by a random
    rotation per point (seeded: the result is deterministic), so that descent directions off the
    grid's axes are found at the kinks of the max; the step halves after two rounds without gain."""
    rng = np.random.default_rng(0)
    total = float(_leg_times(legs, vel).sum())
    step = _STEP0 * math.sqrt(legs.a * float(np.median(np.linalg.norm(legs.delta, axis=1))))
    fails, rounds = 0, 0
    while step >= _MIN_STEP:
        rounds += 1
        offsets = _OFFSETS[None] if rounds % 2 else _OFFSETS @ _random_rotations(rng, len(vel) - 2).transpose(0, 2, 1)
        new, t = _dp(legs, vel, vel[1:-1, None, :] + step * offsets)
        if t < total - 1e-12:
            vel, total, fails = new, t, 0
        else:
            fails += 1
            if fails == 2:
                step, fails = 0.5 * step, 0
    return vel


def _random_rotations(rng: np.random.Generator, n: int) -> np.ndarray:
    """``(n, 3, 3)`` rotation matrices from uniformly random unit quaternions."""
    w, x, y, z = (lambda q: (q / np.linalg.norm(q, axis=1, keepdims=True)).T)(rng.normal(size=(n, 4)))
    return np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
                     2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
                     2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], axis=1).reshape(n, 3, 3)


def _leg_times(legs: _Legs, vel: np.ndarray) -> np.ndarray:
    """``(K-1,)`` relaxed leg times for the velocities ``vel`` ``(K, 3)`` at the points."""
    n = len(legs.delta)
    return np.array([float(legs.time(k, vel[k][None], None if k == n - 1 else vel[k + 1][None]).ravel()[0])
                     for k in range(n)])
