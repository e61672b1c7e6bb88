"""The teacher's observation sets (``env.observation``), one registered entry each.

The env gathers what a set may read into an :class:`ObsState` once per step (a narrow, typed state, never the
env itself) and calls the set. Two ship:

* ``state`` (default): the observation every Table I teacher was trained on, 35 numbers: p, v, R(q), omega,
  last action, next target - p, γ - p, path point - p, path tangent, progress fraction, in ``env.obs_frame``.
  On a fixed map it lets a policy fly by memory: it knows the obstacles only through p and the guiding path.
* ``perceive``: what avoiding obstacles it has never seen needs, and no world position: v, the four path
  vectors (next target, γ(t), the nearest path point, the tangent) in the body frame, R(q), omega, last action,
  progress fraction, a ring of body-frame ranges to the obstacles of the vehicle's own layout
  (:class:`pafl.sensors.ranges.RangeRing`) and, with ``nearest: K``, the nearest surface point of each of the K
  nearest obstacles in the body frame (:meth:`pafl.geometry.Geometry.nearest`): a ring of rays 22.5° apart misses a
  0.1 m column 3 m away, a nearest point does not.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from pafl.geometry import Geometry
from pafl.registry import OBSERVATIONS
from pafl.sensors.ranges import RangeRing, RingConfig

FRAMES = ("world", "body", "case", "case_rel")
# perceive's numbers before its rays: v 3, R(q) 9, omega 3, last action 4, then with its path the four route vectors
# 12 and the progress 1 (32), without it the next target 3 (22); the first 22 of both are the same numbers
PERCEIVE_PATH_DIM, PERCEIVE_OWN_DIM = 32, 22


@dataclass
class ObsState:
    """What an observation set may read (SI units, world frame unless named).

    Attributes:
        pos, vel: ``(N, 3)``. quat: ``(N, 4)`` body -> world. rot: ``(N, 3, 3)`` R(q). omega: ``(N, 3)`` body rates.
        last_action: ``(N, 4)``. rel: ``(N, 4, 3)`` next target - p, γ - p, path point - p, path tangent.
        progress: ``(N, 1)`` s / path length. case_frame: ``(N, 3, 3)`` case start frame -> world.
        case_start: ``(N, 3)``. layout: ``(N,)`` each env's layout in a bank of drawn layouts, else None.
    """

    pos: torch.Tensor
    vel: torch.Tensor
    quat: torch.Tensor
    rot: torch.Tensor
    omega: torch.Tensor
    last_action: torch.Tensor
    rel: torch.Tensor
    progress: torch.Tensor
    case_frame: torch.Tensor
    case_start: torch.Tensor
    layout: torch.Tensor | None


@OBSERVATIONS.register("state")
class StateObservation:
    """Table I's teacher observation (35): p, v, R(q) (9), omega, last action (4), next target - p, γ - p,
    path point - p, path tangent, progress fraction. p and R(q) in the world frame, omega in the body frame;
    v and the relative vectors in ``frame``: world; body (Rᵀ x); case (the case start's frame, p too); case_rel
    (as case, p in the world frame)."""

    def __init__(self, geometry: Geometry, frame: str = "world"):
        if frame not in FRAMES:
            raise ValueError(f"env.obs_frame={frame!r} must be one of {', '.join(FRAMES)}")
        self.frame = frame
        self.num_obs = 35

    def __call__(self, s: ObsState) -> torch.Tensor:
        p, rot = s.pos, s.rot
        rel = torch.cat((s.vel[:, None, :], s.rel), dim=1)  # (N, 5, 3)
        if self.frame == "body":
            rel = rel @ rot  # row vectors: x_b = Rᵀ x_w
        elif self.frame in ("case", "case_rel"):
            if self.frame == "case":
                p = ((p - s.case_start)[:, None, :] @ s.case_frame).squeeze(1)
            rel, rot = rel @ s.case_frame, s.case_frame.transpose(1, 2) @ rot
        return torch.cat((p, rel[:, 0], rot.reshape(-1, 9), s.omega, s.last_action, rel[:, 1:].reshape(-1, 12),
                          s.progress), dim=-1)


@OBSERVATIONS.register("perceive")
class PerceiveObservation:
    """A teacher that perceives (32 + rays + 3 nearest): v, next target - p, γ - p, path point - p and the path
    tangent in the body frame (Rᵀ x), R(q) (9, world), omega (body), last action (4), progress fraction, the ranges
    of a body-frame ring of rays (m, ``max_range`` where clear), then the nearest surface points of the ``nearest``
    nearest obstacles minus p, body frame (zeros beyond ``max_range``). No world position: what lies ahead is known
    from the ranges, the nearest points and the collision-free reference γ(t), not from where on a map it is.

    Args:
        azimuths, elevations_deg, max_range, azimuth_span_deg: the ring (:class:`pafl.sensors.ranges.RingConfig`;
            a span under 360 keeps its rays inside a forward fan, e.g. the student camera's field of view).
        nearest: how many nearest obstacles' surface points (0: none).
        path: the guiding path's γ - p, path point - p, tangent and progress (false: left out, 32 -> 22 numbers:
            the teacher knows of its route only the next target, as its vision student does).
        frame: the env's ``obs_frame``, which this set does not read (it is always the body frame).
    """

    def __init__(self, geometry: Geometry, frame: str = "world", azimuths: int = 16,
                 elevations_deg: tuple[float, ...] = (-25.0, 0.0, 25.0), max_range: float = 5.0, nearest: int = 0,
                 azimuth_span_deg: float = 360.0, path: bool = True):
        if isinstance(nearest, bool) or not isinstance(nearest, int) or nearest < 0:
            raise ValueError(f"env.observation.nearest={nearest!r}: give an integer >= 0")
        if not isinstance(path, bool):
            raise ValueError(f"env.observation.path={path!r}: give true or false")
        self.ring = RangeRing(geometry, RingConfig(int(azimuths), tuple(elevations_deg), float(max_range),
                                                    float(azimuth_span_deg)))
        self.geometry, self.nearest, self.max_range, self.path = geometry, nearest, float(max_range), path
        self.num_obs = (PERCEIVE_PATH_DIM if path else PERCEIVE_OWN_DIM) + self.ring.cfg.num_rays + 3 * nearest

    def __call__(self, s: ObsState) -> torch.Tensor:
        rel = torch.cat((s.vel[:, None, :], s.rel), dim=1) @ s.rot  # (N, 5, 3) body frame
        route = [rel[:, 1:].reshape(-1, 12), s.progress] if self.path else [rel[:, 1]]
        parts = [rel[:, 0], s.rot.reshape(-1, 9), s.omega, s.last_action, *route,
                 self.ring.measure(s.pos, s.quat, s.layout, rot=s.rot)]
        if self.nearest:
            pts, _ = self.geometry.nearest(s.pos, self.nearest, self.max_range, layout=s.layout)
            parts.append(((pts.to(s.pos.device) - s.pos[:, None, :]) @ s.rot).reshape(len(s.pos), -1))
        return torch.cat(parts, dim=-1)
