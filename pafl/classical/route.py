"""Routes on a case's guiding path, and the collision check that grows them.

The first route is the case's targets (waypoints, gate centres, the goal), fixed points at their arc
lengths on the guiding path. :func:`plan_collision_free` solves it (:class:`~pafl.classical.planner.PMMPlanner`)
and samples the trajectory ``samples_per_segment`` times per interval: each chord between samples must
keep ``env.clearance + policy.planner.margin`` from every obstacle (:meth:`Geometry.segment_clear`,
conservative) and stay that far inside the bounds. For each run of failing chords the deepest sample
is projected onto the guiding path (within the failing leg's stretch of it), and a *via ball* is added
there: centred on the path point, radius ``0.9 * (sdf(centre) - clearance)``, so the whole ball is free
space (the guiding path keeps ``path.clearance``, 0.45 m by default, from obstacles); the trajectory
may pass anywhere inside it, which lets it cut the path's corners. A failing run next to an existing
via ball halves that ball's radius instead. The route is solved again, at most ``max_rounds`` times;
a trajectory still not clear raises :class:`~pafl.classical.planner.PlanError` naming the case.
"""

from __future__ import annotations

import contextlib
import math

import numpy as np
import torch

from pafl.classical.planner import PlanError, PMMPlanner, Route, Trajectory
from pafl.geometry import Geometry
from pafl.path import GuidingPath
from pafl.worlds.world import Case, World

_MIN_GAP_M = 0.1  # m of path: a new via ball this close to a route point shrinks that point's ball instead
_BALL_FILL = 0.9  # fraction of a path point's free radius that its via ball takes


def case_route(case: Case, path: GuidingPath) -> Route:
    """The case's targets as fixed route points: arc lengths ``path.target_s``, gate normals where gated."""
    centers = np.asarray(case.targets, dtype=float)
    normal = np.zeros_like(centers)
    for i, g in enumerate(case.target_gates):
        if g is not None:
            normal[i] = (math.cos(g.yaw), math.sin(g.yaw), 0.0)
    return Route(path.target_s.cpu().numpy().astype(float), centers, np.zeros(len(centers)), normal)


class CollisionCheck:
    """Chord test of sampled trajectories against a world's obstacles and bounds.

    Args:
        world: obstacles and flight volume. clearance: m, the distance every chord must keep.
        samples_per_segment: samples per constant-acceleration interval.
    """

    def __init__(self, world: World, clearance: float, samples_per_segment: int):
        self.geometry: Geometry = world.geometry.to("cpu")
        self.clearance, self.n = float(clearance), int(samples_per_segment)
        self.lo = np.asarray(world.bounds_min, dtype=float) + self.clearance
        self.hi = np.asarray(world.bounds_max, dtype=float) - self.clearance

    def failing(self, traj: Trajectory) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Sample times ``(S + 1,)`` s, positions ``(S + 1, 3)`` m, and ``(S,)`` bool: chords that fail."""
        t = np.linspace(0.0, traj.duration, self.n * len(traj.t0) + 1)
        p, _ = traj.sample(t)
        pt = torch.as_tensor(p, dtype=torch.float32)
        clear = self.geometry.segment_clear(pt[:-1], pt[1:], self.clearance).numpy()
        inside = ((p >= self.lo) & (p <= self.hi)).all(1)
        return t, p, ~clear | ~inside[:-1] | ~inside[1:]


def plan_collision_free(planner: PMMPlanner, check: CollisionCheck, path: GuidingPath, start, v0,
                        route: Route, guess: Trajectory | None = None, what: str = "case",
                        rounds: int | None = None) -> Trajectory:
    """A trajectory from ``start`` ``(3,)`` at ``v0`` ``(3,)`` through ``route`` that passes
    :class:`CollisionCheck`, growing the route with via balls in ``route.mode`` for at most ``rounds``
    rounds (default ``max_rounds``); ``guess`` warm-starts the first solve. Raises :class:`PlanError`
    naming ``what``."""
    traj = planner.solve(start, v0, route, guess, what)
    for _ in range(planner.cfg.max_rounds if rounds is None else rounds):
        t, p, bad = check.failing(traj)
        if not bad.any():
            return traj
        try:
            if route.mode == "push":  # the first failing stretch, pushed to either side: keep the faster
                tries = []
                for side in (1.0, -1.0):
                    r = _pushed_route(route, traj, t, p, bad, check, side)
                    if r is not None:
                        with contextlib.suppress(PlanError):
                            tries.append((planner.solve(start, v0, r[0], traj, what, r[1]), r[0]))
                if not tries:
                    raise PlanError("no sideways push clears the first failing stretch")
                traj, route = min(tries, key=lambda x: x[0].duration)
            else:
                route, times = _grown(route, traj, t, p, bad, check, path)
                traj = planner.solve(start, v0, route, traj, what, times)
        except PlanError as e:
            raise PlanError(f"{what}: {e}") from None
    raise PlanError(f"{what}: no collision-free trajectory (clearance {check.clearance:.2f} m) after "
                    f"{planner.cfg.max_rounds} rounds of via balls ({route.mode}); raise policy.planner.max_rounds "
                    f"or lower policy.planner.margin")


def plan_case(planner: PMMPlanner, check: CollisionCheck, path: GuidingPath, case: Case, start, v0,
              what: str = "case") -> Trajectory:
    """The faster of the ways of growing the case's route (``planner.cfg.modes``, see :data:`MODES`) that
    reach a collision-free trajectory; :class:`PlanError` when none does."""
    for i, c in enumerate(case.targets):  # a fixed point no via ball can move: fail at once, naming it
        if _free(check, np.asarray(c, dtype=float)) < 0.0:
            what_pt = "the goal" if i == len(case.targets) - 1 else f"waypoint {i + 1}"
            raise PlanError(f"{what}: {what_pt} {list(c)} is closer than the planner's clearance "
                            f"{check.clearance:.2f} m to an obstacle, so no trajectory through it is collision-free")
    best, errors = None, []
    for mode in planner.cfg.modes:
        route = case_route(case, path)
        route.mode = mode
        try:
            traj = plan_collision_free(planner, check, path, start, v0, route, what=what)
        except PlanError as e:
            errors.append(str(e))
            continue
        if best is None or traj.duration < best.duration:
            best = traj
    if best is None:
        raise PlanError("; ".join(errors))
    return best


MODES = ("push", "path")
"""``push``: a via ball where the failing chord's deepest sample is pushed out of the obstacle along the
SDF gradient's part across the flight direction (a local repair: the trajectory keeps its homotopy, fine
among columns). ``path``: a via ball on the guiding path (its topology: rooms, doors, storeys)."""
PUSH_RADIUS_M = 0.05
_PUSH_STEP_M, _PUSH_MAX_M = 0.02, 2.0  # m, the sideways search of a pushed via ball
_PUSH_MIN_FREE_M, _PUSH_WINDOW_M = 0.02, 0.3  # m: the least room a pushed centre needs, and how far past the
# first free point the search looks for more room (up to 2 * PUSH_RADIUS_M)


def _grown(route: Route, traj: Trajectory, t: np.ndarray, p: np.ndarray, bad: np.ndarray,
           check: CollisionCheck, path: GuidingPath) -> tuple[Route, np.ndarray]:
    """``route`` with a via ball on the guiding path (or a neighbouring ball shrunk) for each run of failing
    chords, and when ``traj`` passes each of its points (s; to warm-start the next solve)."""
    s_pts = np.r_[0.0, route.s]
    ends = np.r_[0.0, np.cumsum(traj.leg_times)]
    s, center, radius, normal = (list(x) for x in (route.s, route.center, route.radius, route.normal))
    times = list(ends[1:])
    sdf = check.geometry.sdf(torch.as_tensor(p, dtype=torch.float32)).numpy()
    changed = False
    for run in _runs(bad):
        i = run[np.argmin(np.minimum(sdf[run], sdf[run + 1]))]  # the deepest chord of the run
        k = _leg_of(ends, t[i], len(route))
        s_new = _project(path, p[i], s_pts[k], s_pts[k + 1])
        near = int(np.argmin(np.abs(np.asarray(s) - s_new)))
        if abs(s[near] - s_new) < _MIN_GAP_M or s_pts[k + 1] - s_pts[k] < 2 * _MIN_GAP_M:
            if radius[near] > 0.0:  # shrink the neighbouring via ball; a fixed point cannot give way
                radius[near] *= 0.5
                changed = True
            continue
        c = path.point_at(torch.tensor([s_new], dtype=path.vertices.dtype)).cpu().numpy()[0].astype(float)
        j = int(np.searchsorted(np.asarray(s), s_new))
        for lst, val in ((s, s_new), (center, c), (radius, _BALL_FILL * max(_free(check, c), 0.0)),
                         (normal, np.zeros(3)), (times, float(t[i]))):
            lst.insert(j, val)
        changed = True
    if not changed:
        raise PlanError("the failing stretches of the trajectory cannot be repaired by via balls on the guiding "
                        "path: waypoints or the goal too close to an obstacle?")
    grown = Route(np.asarray(s), np.asarray(center), np.asarray(radius), np.asarray(normal), route.mode)
    return grown, np.asarray(times)


def _pushed_route(route: Route, traj: Trajectory, t: np.ndarray, p: np.ndarray, bad: np.ndarray,
                  check: CollisionCheck, side: float) -> tuple[Route, np.ndarray] | None:
    """``route`` with a via ball pushed to ``side`` (+1 or -1, :func:`_pushed`) of the middle of the first
    run of failing chords, and when ``traj`` passes each point; None where that side has no free point.
    The new point's order key interpolates the leg's ends by time."""
    run = _runs(bad)[0]
    m = int(run[len(run) // 2])
    c, r = _pushed(check, p[m], p[m + 1] - p[m], side)
    if c is None:
        return None
    s_pts = np.r_[0.0, route.s]
    ends = np.r_[0.0, np.cumsum(traj.leg_times)]
    k = _leg_of(ends, t[m], len(route))
    frac = float(np.clip((t[m] - ends[k]) / max(ends[k + 1] - ends[k], 1e-9), 0.02, 0.98))
    key = s_pts[k] + frac * (s_pts[k + 1] - s_pts[k])
    j = int(np.searchsorted(route.s, key))
    grown = Route(np.insert(route.s, j, key), np.insert(route.center, j, c, axis=0), np.insert(route.radius, j, r),
                  np.insert(route.normal, j, np.zeros(3), axis=0), route.mode)
    return grown, np.insert(ends[1:], j, t[m])


def _leg_of(ends: np.ndarray, t: float, legs: int) -> int:
    """The leg (``0..legs-1``) that time ``t`` falls in, ``ends`` ``(legs + 1,)`` its start and end times."""
    return int(np.clip(np.searchsorted(ends, t, side="right") - 1, 0, legs - 1))


def _free(check: CollisionCheck, c: np.ndarray) -> float:
    """m of free space around ``c`` ``(3,)`` beyond the clearance."""
    return float(check.geometry.sdf(torch.as_tensor(c[None], dtype=torch.float32))[0]) - check.clearance


def _pushed(check: CollisionCheck, p: np.ndarray, v: np.ndarray, side: float) -> tuple[np.ndarray | None, float]:
    """``p`` moved sideways (perpendicular to the velocity ``v``, towards ``side`` = +1 or -1) out of the
    obstacle, and its ball radius: the nearest point of the first free stretch with ``2 * PUSH_RADIUS_M``
    beyond the clearance, or the roomiest within ``_PUSH_WINDOW_M`` of its start; ``(None, 0)`` where none
    lies within ``_PUSH_MAX_M``. The direction is the SDF gradient's part across ``v`` (central
    differences); where that vanishes (a chord through an obstacle's centre), the horizontal left of ``v``."""
    h = 1e-3
    q = torch.as_tensor(np.vstack((p + np.eye(3) * h, p - np.eye(3) * h)), dtype=torch.float32)
    d = check.geometry.sdf(q).numpy().astype(float)
    grad = (d[:3] - d[3:]) / (2 * h)
    vh = v / max(np.linalg.norm(v), 1e-9)
    across = grad - (grad @ vh) * vh
    if np.linalg.norm(across) < 0.2 * max(np.linalg.norm(grad), 1e-9) or not np.isfinite(across).all():
        across = np.cross([0.0, 0.0, 1.0], vh)
    if np.linalg.norm(across) < 1e-6:
        return None, 0.0
    u = side * across / np.linalg.norm(across)
    cand = p + np.arange(1, int(_PUSH_MAX_M / _PUSH_STEP_M) + 1)[:, None] * _PUSH_STEP_M * u
    free = check.geometry.sdf(torch.as_tensor(cand, dtype=torch.float32)).numpy() - check.clearance
    inside = ((cand >= check.lo) & (cand <= check.hi)).all(1)
    ok = (free >= _PUSH_MIN_FREE_M) & inside
    if not ok.any():
        return None, 0.0
    first = int(np.argmax(ok))
    window = np.arange(first, min(first + int(_PUSH_WINDOW_M / _PUSH_STEP_M) + 1, len(cand)))
    window = window[inside[window] & (np.cumprod(ok[window]) > 0)]  # the first free stretch only
    i = int(window[np.argmax(np.minimum(free[window], 2 * PUSH_RADIUS_M) - 1e-3 * window)])  # nearest with room
    return cand[i], min(PUSH_RADIUS_M, _BALL_FILL * float(free[i]))


def _runs(bad: np.ndarray) -> list[np.ndarray]:
    """Indices of each run of consecutive True entries of ``bad``."""
    idx = np.nonzero(bad)[0]
    return np.split(idx, np.nonzero(np.diff(idx) > 1)[0] + 1) if len(idx) else []


def _project(path: GuidingPath, p: np.ndarray, s_lo: float, s_hi: float) -> float:
    """Arc length of ``p``'s projection onto the path between ``s_lo`` and ``s_hi`` (kept inside, off the ends)."""
    mid = 0.5 * (s_lo + s_hi)
    half = 0.5 * (s_hi - s_lo)
    s, _ = path.project(torch.as_tensor(p[None], dtype=path.vertices.dtype), torch.tensor([mid]), (-half, half))
    return float(np.clip(float(s[0]), s_lo + _MIN_GAP_M, s_hi - _MIN_GAP_M)) if s_hi - s_lo > 2 * _MIN_GAP_M else mid
