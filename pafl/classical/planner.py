"""The classical planner: a minimum-time point-mass trajectory through a case's guiding path.

The vehicle is the point mass of :mod:`pafl.eval.pmm` (``p'' = u + g_w``, ``||u|| <= a_max``, the
Teissing et al. RA-L 2024 / Penicka & Scaramuzza RA-L 2022 model), here solved for a *feasible*
trajectory instead of a lower bound. The route is a list of points on the guiding path (its vertices,
so every waypoint and gate centre, plus points added where a trajectory came too close to an
obstacle); the trajectory passes every point in order, starts at the given velocity and ends at the
goal with a free velocity.

Formulation (a nonlinear programme solved by IPOPT through casadi). Leg ``k`` (point k to k+1) has a
free duration ``T_k`` split into ``segments`` equal intervals of constant thrust acceleration
``u_kj`` with ``||u_kj||^2 <= a_max^2``; the velocity at every inner point is a free variable; the
end of each leg must meet the next point with the next leg's start velocity (exact for constant
acceleration); the objective is ``sum_k T_k``. So the waypoint velocities are optimised jointly with
the thrust, not sampled. At a point standing in a gate the velocity must cross the gate forwards at
``gate_speed`` m/s or more. The first solve starts from :func:`pafl.eval.pmm.pmm_solve` (its leg
times and waypoint velocities); later solves of the same route start from the previous solution.

Collision check (:func:`plan_route`): the trajectory is sampled ``samples_per_segment`` times per
interval and each chord between samples must keep ``clearance`` from every obstacle
(:meth:`Geometry.segment_clear`, conservative) and stay inside the bounds by the same margin. A leg
that fails gets the guiding-path point halfway (in arc length) between its ends, and the route is
solved again, at most ``max_splits`` rounds; what is still not clear raises :class:`PlanError`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import torch

from pafl.dynamics.base import GRAVITY
from pafl.eval.pmm import pmm_solve
from pafl.geometry import Geometry

_GW = np.array([0.0, 0.0, -GRAVITY])
_MIN_SPLIT_M = 0.1  # a leg shorter than this along the path is not split any further


class PlanError(RuntimeError):
    """No collision-free trajectory was found (the message names the case)."""


@dataclass(frozen=True)
class PlannerConfig:
    """Planner parameters (``policy.planner`` in YAML).

    Attributes:
        segments: constant-thrust intervals per leg.
        margin: m added to the env's contact clearance for the collision check of the trajectory.
        gate_speed: m/s, least forward speed through a gate.
        max_splits: rounds of adding path points where the trajectory collides.
        samples_per_segment: collision-check samples per interval.
        max_iter: IPOPT iterations per solve.
    """

    segments: int = 8
    margin: float = 0.1
    gate_speed: float = 1.0
    max_splits: int = 8
    samples_per_segment: int = 8
    max_iter: int = 1000

    def __post_init__(self) -> None:
        for k in ("segments", "max_splits", "samples_per_segment", "max_iter"):
            if int(getattr(self, k)) < (0 if k == "max_splits" else 1):
                raise ValueError(f"policy.planner.{k}={getattr(self, k)} must be a positive integer")
        if self.margin < 0 or self.gate_speed < 0:
            raise ValueError("policy.planner.margin and policy.planner.gate_speed must be >= 0")


@dataclass
class Trajectory:
    """A piecewise-constant-acceleration trajectory, ``J`` intervals.

    Attributes:
        t0: ``(J,)`` s, start time of each interval. p0, v0: ``(J, 3)`` m, m/s at its start.
        acc: ``(J, 3)`` m/s^2, kinematic acceleration (thrust + gravity) over it. duration: s.
        leg_times: ``(K,)`` s per leg. points: ``(K + 1, 3)`` the route it passes.
        point_s: ``(K + 1,)`` arc length of each route point on the guiding path (m).
        thrust: ``(J, 3)`` the solver's variables ``u`` (m/s^2), kept to warm-start a re-solve.
        point_vel: ``(K - 1, 3)`` m/s at the inner points.
    """

    t0: np.ndarray
    p0: np.ndarray
    v0: np.ndarray
    acc: np.ndarray
    duration: float
    leg_times: np.ndarray
    points: np.ndarray
    point_s: np.ndarray
    thrust: np.ndarray
    point_vel: np.ndarray

    def sample(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Positions and velocities ``(S, 3)`` at times ``t`` ``(S,)`` s (clamped to ``[0, duration]``)."""
        t = np.clip(t, 0.0, self.duration)
        j = np.clip(np.searchsorted(self.t0, t, side="right") - 1, 0, len(self.t0) - 1)
        tau = (t - self.t0[j])[:, None]
        return self.p0[j] + self.v0[j] * tau + 0.5 * self.acc[j] * tau**2, self.v0[j] + self.acc[j] * tau


# ---------------------------------------------------------------------- the programme
class _Solver:
    """The NLP for one route length ``K`` legs and ``M`` segments per leg, built once and reused."""

    def __init__(self, legs: int, cfg: PlannerConfig, a_max: float):
        import casadi as ca

        K, M = legs, cfg.segments
        self.K, self.M = K, M
        T = ca.SX.sym("T", K)
        U = ca.SX.sym("U", 3, K * M)
        V = ca.SX.sym("V", 3, max(K - 1, 0))
        P = ca.SX.sym("P", 3, K + 1)
        v0 = ca.SX.sym("v0", 3)
        N = ca.SX.sym("N", 3, max(K - 1, 0))  # gate normal per inner point (0 where none)
        vmin = ca.SX.sym("vmin", max(K - 1, 0))
        g, eq, ineq = ca.DM(_GW.tolist()), [], []
        w = ca.DM([M - j - 0.5 for j in range(M)])
        for k in range(K):
            h = T[k] / M
            a = U[:, k * M:(k + 1) * M] + ca.repmat(g, 1, M)
            vs = v0 if k == 0 else V[:, k - 1]
            eq.append(vs * T[k] + h * h * ca.mtimes(a, w) - (P[:, k + 1] - P[:, k]))
            if k < K - 1:
                eq.append(vs + h * ca.sum2(a) - V[:, k])
                ineq.append(ca.dot(V[:, k], N[:, k]) - vmin[k])
        norms = ca.sum1(U * U).T - a_max**2
        x = ca.vertcat(T, ca.vec(U), ca.vec(V))
        p = ca.vertcat(ca.vec(P), v0, ca.vec(N), vmin)
        self.n_eq, self.n_gate, self.n_norm = 3 * (2 * K - 1), K - 1, K * M
        nlp = {"x": x, "p": p, "f": ca.sum1(T), "g": ca.vertcat(*eq, *ineq, norms)}
        opts = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", "ipopt.max_iter": cfg.max_iter,
                "ipopt.tol": 1e-8}
        self.fn = ca.nlpsol("pmm_min_time", "ipopt", nlp, opts)
        big = 1e20
        self.lbx = np.r_[np.full(K, 1e-3), np.full(3 * K * M + 3 * (K - 1), -big)]
        self.ubx = np.r_[np.full(K, 1e3), np.full(3 * K * M + 3 * (K - 1), big)]
        self.lbg = np.r_[np.zeros(self.n_eq), np.zeros(self.n_gate), np.full(self.n_norm, -big)]
        self.ubg = np.r_[np.zeros(self.n_eq), np.full(self.n_gate, big), np.zeros(self.n_norm)]

    def solve(self, points: np.ndarray, v0: np.ndarray, normals: np.ndarray, vmin: np.ndarray,
              guess: tuple[np.ndarray, np.ndarray, np.ndarray]) -> tuple[np.ndarray, np.ndarray, np.ndarray, bool]:
        """Leg times ``(K,)``, thrust ``(K * M, 3)``, inner velocities ``(K - 1, 3)`` and whether IPOPT converged."""
        K, M = self.K, self.M
        x0 = np.r_[guess[0], guess[1].reshape(-1), guess[2].reshape(-1)]
        p = np.r_[points.reshape(-1), v0, normals.reshape(-1), vmin]
        r = self.fn(x0=x0, p=p, lbx=self.lbx, ubx=self.ubx, lbg=self.lbg, ubg=self.ubg)
        ok = bool(self.fn.stats()["success"])
        x = np.asarray(r["x"]).ravel()
        return x[:K], x[K:K + 3 * K * M].reshape(K * M, 3), x[K + 3 * K * M:].reshape(K - 1, 3), ok


class PMMPlanner:
    """Minimum-time PMM trajectories through routes on one world's geometry.

    Args:
        cfg: planner parameters. a_max: the vehicle's largest thrust acceleration, m/s^2.
        geometry: the world's obstacles. bounds: ``(lo, hi)`` corners of the flight volume, m.
        clearance: the env's contact clearance, m (the check keeps ``clearance + cfg.margin``).
    """

    def __init__(self, cfg: PlannerConfig, a_max: float, geometry: Geometry, bounds: tuple, clearance: float):
        if not a_max > GRAVITY:
            raise ValueError(f"policy: the vehicle cannot hover (a_max {a_max:.2f} m/s^2)")
        self.cfg, self.a_max, self.geometry = cfg, float(a_max), geometry.to("cpu")
        self.check_clearance = float(clearance) + cfg.margin
        self.lo = np.asarray(bounds[0], dtype=float) + self.check_clearance
        self.hi = np.asarray(bounds[1], dtype=float) - self.check_clearance
        self._solvers: dict[int, _Solver] = {}

    def solve(self, points: np.ndarray, point_s: np.ndarray, v0: np.ndarray, normals: np.ndarray,
              guess: Trajectory | None = None, what: str = "route") -> Trajectory:
        """The minimum-time trajectory through ``points`` ``(K + 1, 3)`` from velocity ``v0`` (no collision check).

        ``normals`` ``(K + 1, 3)``: each point's gate normal (zero rows where none). ``guess``: a trajectory
        through a route of the same length to start from; None starts from :func:`pafl.eval.pmm.pmm_solve`.
        """
        K, M = len(points) - 1, self.cfg.segments
        if K < 1:
            raise PlanError(f"{what}: a route needs two points")
        solver = self._solvers.get(K) or self._solvers.setdefault(K, _Solver(K, self.cfg, self.a_max))
        inner_n = normals[1:-1]
        vmin = np.where(np.abs(inner_n).sum(1) > 0, self.cfg.gate_speed, 0.0)
        if guess is not None and len(guess.leg_times) == K:
            start = (guess.leg_times, guess.thrust, guess.point_vel)
        else:
            start = self._initial_guess(points, v0, inner_n, vmin)
        T, U, V, ok = solver.solve(points, v0, inner_n, vmin, start)
        if not ok:
            raise PlanError(f"{what}: IPOPT found no minimum-time trajectory through {K + 1} points")
        return _trajectory(points, point_s, v0, T, U, V, M)

    def _initial_guess(self, points, v0, inner_n, vmin) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Leg times and inner velocities of the PMM relaxation (:func:`pafl.eval.pmm.pmm_solve`), stretched
        by 1.2 so the guess has spare thrust, with each leg's constant thrust that meets its velocities."""
        r = pmm_solve(points, self.a_max, v0)
        T = np.maximum(1.2 * r.leg_times, 1e-2)
        V = r.velocities[1:-1] / 1.2
        V = V + np.maximum(vmin - (V * inner_n).sum(1), 0.0)[:, None] * inner_n  # forwards through gates
        vs = np.vstack((v0[None], V))
        ve = np.vstack((V, vs[-1:]))  # the last leg: keep its start velocity
        U = (ve - vs) / T[:, None] - _GW
        return T, np.repeat(U, self.cfg.segments, axis=0), V

    def collides(self, traj: Trajectory) -> np.ndarray:
        """``(K,)`` bool: the legs of ``traj`` whose sampled chords leave ``clearance`` or the bounds."""
        n = self.cfg.samples_per_segment
        t = np.linspace(0.0, traj.duration, n * len(traj.t0) + 1)
        p, _ = traj.sample(t)
        pt = torch.as_tensor(p, dtype=torch.float32)
        clear = self.geometry.segment_clear(pt[:-1], pt[1:], self.check_clearance).numpy()
        inside = ((p >= self.lo) & (p <= self.hi)).all(1)
        bad = ~clear | ~inside[:-1] | ~inside[1:]
        leg = np.clip(np.searchsorted(np.cumsum(traj.leg_times), 0.5 * (t[:-1] + t[1:])), 0, len(traj.leg_times) - 1)
        return np.bincount(leg[bad], minlength=len(traj.leg_times)) > 0


def _trajectory(points, point_s, v0, T, U, V, M) -> Trajectory:
    """The solved variables as a :class:`Trajectory`, integrated exactly interval by interval."""
    K = len(T)
    h = np.repeat(T / M, M)
    acc = U + _GW
    t0 = np.r_[0.0, np.cumsum(h)[:-1]]
    p0, v = np.zeros((K * M, 3)), np.zeros((K * M, 3))
    p, vel = points[0].astype(float), np.asarray(v0, dtype=float)
    for j in range(K * M):
        if j % M == 0:  # every leg starts exactly at its point (removes the solver's residual)
            p = points[j // M].astype(float)
        p0[j], v[j] = p, vel
        p = p + vel * h[j] + 0.5 * acc[j] * h[j] ** 2
        vel = vel + acc[j] * h[j]
    return Trajectory(t0, p0, v, acc, float(T.sum()), T, points, point_s, U, V)


# ---------------------------------------------------------------------- routes on the guiding path
def plan_route(planner: PMMPlanner, path, start: np.ndarray, v0: np.ndarray, route_s: np.ndarray,
               gate_normals: dict[float, np.ndarray], guess: Trajectory | None = None,
               what: str = "case") -> Trajectory:
    """A collision-free trajectory from ``start`` through the guiding-path points at arc lengths ``route_s``.

    Args:
        planner: the solver and collision check. path: the case's :class:`~pafl.path.GuidingPath`.
        start: ``(3,)`` m, where the vehicle is (it need not lie on the path). v0: ``(3,)`` m/s.
        route_s: ``(K,)`` arc lengths of the points after the start (the last one is the goal).
        gate_normals: arc length of a gate waypoint -> its forward normal ``(3,)``.
        guess: a previous trajectory to warm-start from. what: names the case in errors.
    """
    s = np.asarray(route_s, dtype=float)
    for _ in range(planner.cfg.max_splits + 1):
        pts = path.point_at(torch.as_tensor(s, dtype=path.vertices.dtype)).cpu().numpy().astype(float)
        points = np.vstack((np.asarray(start, dtype=float)[None], pts))
        normals = np.zeros_like(points)
        for i, si in enumerate(s):
            for gs, n in gate_normals.items():
                if abs(si - gs) < 1e-4:
                    normals[i + 1] = n
        traj = planner.solve(points, np.r_[0.0, s], np.asarray(v0, dtype=float), normals, guess, what)
        bad = planner.collides(traj)
        if not bad.any():
            return traj
        s_full = np.r_[0.0, s]
        mids = [0.5 * (s_full[k] + s_full[k + 1]) for k in np.nonzero(bad)[0]
                if s_full[k + 1] - s_full[k] > _MIN_SPLIT_M]
        if not mids:
            break
        s, guess = np.sort(np.r_[s, mids]), None
    raise PlanError(f"{what}: no collision-free trajectory (clearance {planner.check_clearance:.2f} m) after "
                    f"{planner.cfg.max_splits} rounds of adding guiding-path points; raise policy.planner.max_splits "
                    f"or lower policy.planner.margin")


def with_config(cfg: PlannerConfig, **changes) -> PlannerConfig:
    """``cfg`` with some fields changed (validated again)."""
    return replace(cfg, **changes)
