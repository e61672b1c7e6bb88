"""The classical planner's solver: a minimum-time point-mass trajectory through a list of points.

The vehicle is the point mass of :mod:`pafl.eval.pmm` (``p'' = u + g_w``, ``||u|| <= a_max``, the
model of Teissing et al. RA-L 2024 and Penicka & Scaramuzza RA-L 2022), here solved for a *feasible*
trajectory rather than a lower bound. The trajectory starts at a given position and velocity and
passes route points in order, ending at the last (the goal) with a free velocity. A route point is
either fixed (a case waypoint, a gate centre, the goal) or a *via ball*: any position within
``radius`` of its centre (free space that the route module adds to steer the trajectory around
obstacles, :mod:`pafl.classical.route`).

Formulation: a nonlinear programme solved by IPOPT through casadi (the casadi/IPOPT pairing is the
maintained tool for small smooth NLPs like this one; torch has no constrained solver). Leg ``k`` has a
free duration ``T_k`` split into ``segments`` equal intervals of constant thrust acceleration ``u_kj``
with ``||u_kj||^2 <= a_max^2``; the position and velocity where each leg ends are free variables
(positions fixed by bounds for fixed points, kept in the ball otherwise); each leg must meet them
exactly (constant acceleration integrates in closed form); the objective is ``sum_k T_k``. So the
waypoint velocities (and via positions) are optimised jointly with the thrust, not sampled. Through a
gate the velocity must point forwards at ``gate_speed`` m/s or more. A first solve starts from a cheap
guess (:meth:`PMMPlanner._initial_guess`); a re-solve of a route of the same length (another start)
starts from the previous solution.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pafl.dynamics.base import GRAVITY

_GW = np.array([0.0, 0.0, -GRAVITY])
_BIG = 1e20
_FREE = 1e6  # m, the ball radius that leaves a fixed point's (bound-fixed) position unconstrained


class PlanError(RuntimeError):
    """No (collision-free) trajectory was found; the message names the case."""


@dataclass(frozen=True)
class PlannerConfig:
    """Planner parameters (``policy.planner`` in YAML).

    Attributes:
        segments: constant-thrust intervals per leg.
        margin: m added to the env's contact clearance (``env.clearance``) by the collision check.
        gate_speed: m/s, least forward speed through a gate.
        max_rounds: rounds of adding via balls where the trajectory collides (:mod:`pafl.classical.route`).
        samples_per_segment: collision-check samples per interval.
        max_iter: IPOPT iterations per solve.
        modes: how via balls are placed (:data:`pafl.classical.route.MODES`), each tried from the case start;
            the faster plan is kept.
    """

    segments: int = 8
    margin: float = 0.1
    gate_speed: float = 1.0
    max_rounds: int = 30
    samples_per_segment: int = 8
    max_iter: int = 3000
    modes: tuple[str, ...] = ("push", "path")

    def __post_init__(self) -> None:
        object.__setattr__(self, "modes", tuple(self.modes))  # YAML gives a list; the config is hashed
        if not self.modes or set(self.modes) - {"push", "path"}:
            raise ValueError(f"policy.planner.modes={list(self.modes)}: give one or both of push, path")
        for k in ("segments", "max_rounds", "samples_per_segment", "max_iter"):
            if int(getattr(self, k)) < 1:
                raise ValueError(f"policy.planner.{k}={getattr(self, k)} must be a positive integer")
        if self.margin < 0 or self.gate_speed < 0:
            raise ValueError(f"policy.planner.margin={self.margin} and policy.planner.gate_speed={self.gate_speed} "
                             "must be >= 0")


@dataclass
class Route:
    """The points a trajectory passes after its start, in order.

    Attributes:
        s: ``(K,)`` arc length of each point's centre on the guiding path, m (orders insertions).
        center: ``(K, 3)`` m. radius: ``(K,)`` m, 0 for a fixed point, else the via ball's radius.
        normal: ``(K, 3)`` forward unit normal of a gate point, zero rows elsewhere.
    """

    s: np.ndarray
    center: np.ndarray
    radius: np.ndarray
    normal: np.ndarray
    mode: str = "path"  # how via balls were placed: "push" or "path" (pafl.classical.route)

    def __len__(self) -> int:
        return len(self.s)


@dataclass
class Trajectory:
    """A piecewise-constant-acceleration trajectory of ``J = K * segments`` intervals.

    Attributes:
        t0: ``(J,)`` s, each interval's start time. p0, v0: ``(J, 3)`` m, m/s at its start.
        acc: ``(J, 3)`` m/s^2, kinematic acceleration (thrust + gravity) over it. duration: s.
        leg_times: ``(K,)`` s. points: ``(K + 1, 3)`` the start and where each leg ends. route: what it passes.
        thrust: ``(J, 3)`` m/s^2 and ``end_vel`` ``(K, 3)`` m/s: the solution, kept to warm-start a re-solve.
    """

    t0: np.ndarray
    p0: np.ndarray
    v0: np.ndarray
    acc: np.ndarray
    duration: float
    leg_times: np.ndarray
    points: np.ndarray
    route: Route
    thrust: np.ndarray
    end_vel: np.ndarray

    def sample(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Positions and velocities ``(S, 3)`` at times ``t`` ``(S,)`` s (clamped to ``[0, duration]``)."""
        t = np.clip(t, 0.0, self.duration)
        j = np.clip(np.searchsorted(self.t0, t, side="right") - 1, 0, len(self.t0) - 1)
        tau = (t - self.t0[j])[:, None]
        return self.p0[j] + self.v0[j] * tau + 0.5 * self.acc[j] * tau**2, self.v0[j] + self.acc[j] * tau


class _Programme:
    """The NLP for routes of ``K`` points and ``M`` segments per leg, built once and reused (parameters:
    start, v0, ball centres, radii, gate normals and speeds)."""

    def __init__(self, K: int, cfg: PlannerConfig, a_max: float):
        import casadi as ca

        M = cfg.segments
        self.K, self.M = K, M
        T, U = ca.SX.sym("T", K), ca.SX.sym("U", 3, K * M)
        X, V = ca.SX.sym("X", 3, K), ca.SX.sym("V", 3, K)  # where each leg ends, and how fast
        p0, v0 = ca.SX.sym("p0", 3), ca.SX.sym("v0", 3)
        C, R, N, vmin = ca.SX.sym("C", 3, K), ca.SX.sym("R", K), ca.SX.sym("N", 3, K), ca.SX.sym("vmin", K)
        g = ca.DM(_GW.tolist())
        w = ca.DM([M - j - 0.5 for j in range(M)])
        eq, ball, gate = [], [], []
        for k in range(K):
            h = T[k] / M
            a = U[:, k * M:(k + 1) * M] + ca.repmat(g, 1, M)
            ps, vs = (p0, v0) if k == 0 else (X[:, k - 1], V[:, k - 1])
            eq += [ps + vs * T[k] + h * h * ca.mtimes(a, w) - X[:, k], vs + h * ca.sum2(a) - V[:, k]]
            d = X[:, k] - C[:, k]
            ball.append(ca.dot(d, d) - R[k] ** 2)
            gate.append(ca.dot(V[:, k], N[:, k]) - vmin[k])
        nlp = {"x": ca.vertcat(T, ca.vec(U), ca.vec(X), ca.vec(V)),
               "p": ca.vertcat(p0, v0, ca.vec(C), R, ca.vec(N), vmin),
               "f": ca.sum1(T), "g": ca.vertcat(*eq, *ball, *gate, (ca.sum1(U * U) - a_max**2).T)}
        opts = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", "ipopt.max_iter": cfg.max_iter,
                "ipopt.tol": 1e-7, "ipopt.acceptable_tol": 1e-5}
        self.fn = ca.nlpsol("pmm_min_time", "ipopt", nlp, opts)
        n_eq = 6 * K
        self.lbg = np.r_[np.zeros(n_eq), np.full(K, -_BIG), np.zeros(K), np.full(K * M, -_BIG)]
        self.ubg = np.r_[np.zeros(n_eq), np.zeros(K), np.full(K, _BIG), np.zeros(K * M)]

    def solve(self, start: np.ndarray, v0: np.ndarray, route: Route, x0: np.ndarray,
              gate_speed: float) -> tuple[np.ndarray, bool]:
        K, M = self.K, self.M
        fixed = route.radius <= 0.0
        lo_x = np.where(fixed[:, None], route.center, -_BIG)
        hi_x = np.where(fixed[:, None], route.center, _BIG)
        lbx = np.r_[np.full(K, 1e-3), np.full(3 * K * M, -_BIG), lo_x.reshape(-1), np.full(3 * K, -_BIG)]
        ubx = np.r_[np.full(K, 1e3), np.full(3 * K * M, _BIG), hi_x.reshape(-1), np.full(3 * K, _BIG)]
        vmin = np.where(np.abs(route.normal).sum(1) > 0, gate_speed, 0.0)
        p = np.r_[start, v0, route.center.reshape(-1), np.where(fixed, _FREE, route.radius),
                  route.normal.reshape(-1), vmin]
        r = self.fn(x0=x0, p=p, lbx=lbx, ubx=ubx, lbg=self.lbg, ubg=self.ubg)
        st = self.fn.stats()
        self.status = st["return_status"]
        return np.asarray(r["x"]).ravel(), bool(st["success"])


class PMMPlanner:
    """Minimum-time PMM trajectories for one vehicle (``a_max``, m/s^2) with one :class:`PlannerConfig`."""

    def __init__(self, cfg: PlannerConfig, a_max: float):
        if not a_max > GRAVITY:
            raise ValueError(f"policy: the vehicle cannot hover (a_max {a_max:.2f} m/s^2)")
        self.cfg, self.a_max = cfg, float(a_max)
        self._programmes: dict[int, _Programme] = {}

    def solve(self, start, v0, route: Route, guess: Trajectory | None = None, what: str = "route",
              guess_times: np.ndarray | None = None) -> Trajectory:
        """The minimum-time trajectory from ``start`` ``(3,)`` m at ``v0`` ``(3,)`` m/s through ``route``.

        ``guess``: a trajectory to start from: through a route of the same length, or resampled at
        ``guess_times`` ``(K,)`` s (when each route point is passed, for a route grown from ``guess``'s);
        None starts from :meth:`_initial_guess`.
        """
        K, M = len(route), self.cfg.segments
        if K < 1:
            raise PlanError(f"{what}: the route is empty")
        start, v0 = np.asarray(start, dtype=float), np.asarray(v0, dtype=float)
        prog = self._programmes.get(K) or self._programmes.setdefault(K, _Programme(K, self.cfg, self.a_max))
        if guess is not None and guess_times is not None:
            x0 = _resampled(guess, np.asarray(guess_times, dtype=float), M)
        elif guess is not None and len(guess.route) == K:
            x0 = np.r_[guess.leg_times, guess.thrust.reshape(-1), guess.points[1:].reshape(-1),
                       guess.end_vel.reshape(-1)]
        else:
            x0 = self._initial_guess(start, v0, route)
        x, ok = prog.solve(start, v0, route, x0, self.cfg.gate_speed)
        if not ok:
            raise PlanError(f"{what}: IPOPT found no minimum-time trajectory through {K} route points ({prog.status})")
        T = x[:K]
        U = x[K:K + 3 * K * M].reshape(K * M, 3)
        X = x[K + 3 * K * M:K + 3 * K * M + 3 * K].reshape(K, 3)
        V = x[K + 3 * K * M + 3 * K:].reshape(K, 3)
        return _trajectory(start, v0, T, U, X, V, route, M)

    def _initial_guess(self, start: np.ndarray, v0: np.ndarray, route: Route) -> np.ndarray:
        """A cheap start for IPOPT: at each point a speed of ``sqrt(a_h d)`` (``a_h`` the horizontal thrust
        acceleration, ``d`` the shorter adjacent leg) along the bisector of its legs (forwards through a gate),
        leg times from the mean of the end speeds, and each leg's constant thrust meeting its velocities."""
        pts = np.vstack((start[None], route.center))
        d = pts[1:] - pts[:-1]
        length = np.maximum(np.linalg.norm(d, axis=1), 1e-6)
        unit = d / length[:, None]
        a_h = math.sqrt(self.a_max**2 - GRAVITY**2)
        nxt = np.vstack((unit[1:], unit[-1:]))
        bis = unit + nxt
        bis /= np.maximum(np.linalg.norm(bis, axis=1, keepdims=True), 1e-9)
        shorter = np.minimum(length, np.r_[length[1:], length[-1]])
        V = bis * np.sqrt(a_h * shorter)[:, None]
        vmin = np.where(np.abs(route.normal).sum(1) > 0, self.cfg.gate_speed, 0.0)
        V = V + np.maximum(vmin - (V * route.normal).sum(1), 0.0)[:, None] * route.normal
        vs = np.vstack((v0[None], V[:-1]))
        T = np.maximum(2.0 * length / np.maximum(np.linalg.norm(vs, axis=1) + np.linalg.norm(V, axis=1), 1e-3), 0.05)
        U = (V - vs) / T[:, None] - _GW
        return np.r_[T, np.repeat(U, self.cfg.segments, axis=0).reshape(-1), route.center.reshape(-1), V.reshape(-1)]


def _resampled(traj: Trajectory, times: np.ndarray, M: int) -> np.ndarray:
    """``traj`` as a start for a route whose points it passes at ``times`` ``(K,)`` s (increasing, the last at
    its end): leg times, its thrust at each new interval's middle, its positions and velocities there."""
    times = np.maximum.accumulate(np.maximum(times, 1e-3))
    T = np.maximum(np.diff(np.r_[0.0, times]), 1e-3)
    mids = (np.r_[0.0, times[:-1]][:, None] + (np.arange(M) + 0.5)[None] / M * T[:, None]).reshape(-1)
    j = np.clip(np.searchsorted(traj.t0, mids, side="right") - 1, 0, len(traj.t0) - 1)
    X, V = traj.sample(times)
    return np.r_[T, (traj.acc[j] - _GW).reshape(-1), X.reshape(-1), V.reshape(-1)]


def _trajectory(start, v0, T, U, X, V, route: Route, M: int) -> Trajectory:
    """The solved variables as a :class:`Trajectory`; each leg restarts exactly at the solver's ``X``."""
    K = len(T)
    h = np.repeat(T / M, M)
    acc = U + _GW
    t0 = np.r_[0.0, np.cumsum(h)[:-1]]
    p0, v = np.zeros((K * M, 3)), np.zeros((K * M, 3))
    points = np.vstack((start[None], X))
    vel_at = np.vstack((v0[None], V))
    p, vel = start.copy(), v0.copy()
    for j in range(K * M):
        if j % M == 0:  # leg start: the solver's point and velocity (removes its residual)
            p, vel = points[j // M].copy(), vel_at[j // M].copy()
        p0[j], v[j] = p, vel
        p = p + vel * h[j] + 0.5 * acc[j] * h[j] ** 2
        vel = vel + acc[j] * h[j]
    return Trajectory(t0, p0, v, acc, float(T.sum()), T, points, route, U, V)
