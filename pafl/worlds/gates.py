"""Gate openings: when a step's straight segment passes *through* a gate.

A case may name, for each waypoint, the gate it stands in (``gates:`` in the map file). Such a
waypoint is reached when the step's segment crosses the gate's plane in the traversal direction
(``yaw_deg``) inside the opening: the annulus' inner disc for a circular gate, the rectangle
between the posts and under the top bar for an open-bottom rectangular gate. A waypoint without a
gate keeps the sphere of ``waypoint_radius`` (the planner's position tolerance).

Why: a racing track is flown *through* its gates. The sampling-based planner's 0.3 m position
tolerance is a planner's constraint on one point; for a learned policy it turns passing a 2 m gate
0.4 m off-centre into a failure (docs/worlds.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

SPHERE, DISC, RECT = 0, 1, 2


@dataclass(frozen=True)
class GateOpening:
    """A gate and its opening. In the gate's frame ``normal`` = (cos yaw, sin yaw, 0) is the traversal
    direction, ``lateral`` = (-sin yaw, cos yaw, 0) points across, z up.

    Attributes:
        name: the gate's name in the map file.
        center: the gate's centre (m); for a rectangular gate, mid-height between the posts.
        yaw: traversal direction (rad).
        kind: ``DISC`` (circular gate) or ``RECT`` (open-bottom rectangular gate).
        radius: DISC: the clear radius (the annulus' inner radius).
        width, height, post: RECT: post centres ``width`` apart, posts and top bar of side ``post``,
            ``height`` tall; the top bar lies under ``center.z + height/2``.
    """

    name: str
    center: tuple[float, float, float]
    yaw: float
    kind: int
    radius: float = 0.0
    width: float = 0.0
    height: float = 0.0
    post: float = 0.0

    @staticmethod
    def circle(name: str, center, yaw: float, inner_radius: float) -> GateOpening:
        return GateOpening(name, tuple(center), yaw, DISC, radius=inner_radius)

    @staticmethod
    def rect(name: str, center, yaw: float, width: float, height: float, post: float) -> GateOpening:
        return GateOpening(name, tuple(center), yaw, RECT, width=width, height=height, post=post)

    @property
    def clear_box(self) -> tuple[float, float, float]:
        """RECT: (half the clear width between the posts, lowest and highest clear z relative to the centre)."""
        return 0.5 * (self.width - self.post), -0.5 * self.height, 0.5 * self.height - self.post


class Openings:
    """The targets of one case as tensors, for the batched crossing test of :meth:`reached`.

    Args:
        targets: ``(T, 3)`` waypoints then the goal.
        gates: one entry per target, a :class:`GateOpening` or None (sphere of ``radius``).
        radius: the sphere radius of targets without a gate (the world's ``waypoint_radius``).
    """

    def __init__(self, targets: torch.Tensor, gates: list[GateOpening | None], radius: float):
        if len(gates) != len(targets):
            raise ValueError(f"{len(gates)} gate entries for {len(targets)} targets")
        dev = targets.device
        self.targets, self.radius = targets, radius
        g = [o or GateOpening("", (0.0, 0.0, 0.0), 0.0, SPHERE) for o in gates]
        self.kind = torch.tensor([o.kind for o in g], device=dev)
        self.any_gate = bool((self.kind != SPHERE).any())
        self.center = torch.tensor([o.center for o in g], device=dev, dtype=targets.dtype).reshape(-1, 3)
        yaw = torch.tensor([o.yaw for o in g], device=dev, dtype=targets.dtype)
        zero = torch.zeros_like(yaw)
        self.normal = torch.stack((yaw.cos(), yaw.sin(), zero), -1)
        self.lateral = torch.stack((-yaw.sin(), yaw.cos(), zero), -1)
        self.params = torch.tensor([[o.radius, *o.clear_box] for o in g], device=dev,
                                   dtype=targets.dtype).reshape(-1, 4)

    def reached(self, a: torch.Tensor, b: torch.Tensor, idx: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Whether each env's step a→b reaches its target ``idx``, and its offset (m) from the target point:
        the segment's closest approach for a sphere, the crossing point's distance for a gate."""
        tgt = self.targets[idx]
        ab = b - a
        t = (((tgt - a) * ab).sum(-1) / (ab * ab).sum(-1).clamp(min=1e-12)).clamp(0.0, 1.0)
        closest = (a + t[:, None] * ab - tgt).norm(dim=-1)
        sphere = closest <= self.radius
        if not self.any_gate:
            return sphere, closest
        kind, c, n, lat, prm = self.kind[idx], self.center[idx], self.normal[idx], self.lateral[idx], self.params[idx]
        sa, sb = ((a - c) * n).sum(-1), ((b - c) * n).sum(-1)
        crossed = (sa < 0.0) & (sb >= 0.0)  # forward through the gate's plane on this step
        u = (-sa / (sb - sa).clamp(min=1e-12)).clamp(0.0, 1.0)  # where a→b meets the plane
        x = a + u[:, None] * ab  # the crossing point
        rel = x - c
        x_lat, x_up = (rel * lat).sum(-1), rel[:, 2]
        inside = torch.where(kind == DISC, x_lat.square() + x_up.square() <= prm[:, 0].square(),
                             (x_lat.abs() <= prm[:, 1]) & (x_up >= prm[:, 2]) & (x_up <= prm[:, 3]))
        through = crossed & inside
        offset = torch.where(kind == SPHERE, closest, (x - tgt).norm(dim=-1))
        return torch.where(kind == SPHERE, sphere, through), offset
