"""Topological PRM (after Penicka & Scaramuzza): the guiding path of a world and case.

Per leg (start -> via points -> waypoint 1 -> ... -> goal): collision-free samples (clearance >= ``clearance``)
in a prolate ellipsoid around the two ends, ``neighbours`` nearest neighbours joined by straight
edges tested with :meth:`Geometry.segment_clear`, Dijkstra; distinct paths by removing the
lowest-clearance node of the last path and searching again; greedy line-of-sight shortening; paths
no longer than ``max_ratio`` x the shortest are kept as the leg's topological alternatives, the
shortest is the guide. Where no path is found the ellipsoid grows and the samples double, a few
times, before :class:`PathError`. ``via`` points (none by default) make the guide pass given points, in order,
between the start and the first waypoint (or the goal): a route through chosen doors, say, where the sampled
roadmap's shortest path takes another. Deterministic for a seed; cached on disk (:func:`cached_path`).
"""

from __future__ import annotations

import hashlib
import heapq
import json
import os
import sys
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import torch

from pafl.geometry import Geometry
from pafl.path.guide import GuidingPath
from pafl.registry import RegistryError, check_keys, field_names
from pafl.schema import COUNT, INDEX, INT, NONNEG, POS, Rule, ranged
from pafl.worlds.world import Case, World

CACHE_VERSION = 1


class PathError(RuntimeError):
    """No collision-free guiding path exists (or none was found) for a case."""


@dataclass(frozen=True)
class PRMConfig:
    """Planner parameters (``path``; metres unless noted)."""

    clearance: float = ranged(0.45, NONNEG)
    samples: int = ranged(300, COUNT)
    neighbours: int = ranged(14, COUNT)
    ellipse_ratio: float = ranged(1.3, Rule("num", lo=1, lo_open=True))  # major axis / focal distance of the ellipsoid
    max_ratio: float = ranged(1.05, Rule("num", lo=1))
    alternatives: int = ranged(6, COUNT)
    attempts: int = ranged(5, COUNT)
    minor_margin: float = ranged(1.0, NONNEG)  # m added to the ellipsoid's semi-minor axes (room to go around)
    shorten_spacing: float = ranged(0.2, POS)  # m, subdivision before each line-of-sight shortening round
    shorten_rounds: int = ranged(3, INDEX)
    seed: int = ranged(0, INT)
    via: tuple[tuple[float, float, float], ...] = ranged((), Rule("points"))  # passed in order before the first target

    def __post_init__(self):
        via = tuple(tuple(float(x) for x in p) for p in self.via)  # YAML lists -> hashable tuples
        if any(len(p) != 3 for p in via):
            raise ValueError(f"path.via={self.via!r}: give [x, y, z] points")
        object.__setattr__(self, "via", via)


PER_CASE_KEY = "per_case"
"""``path.per_case: {<case index>: {<PRMConfig field>: value}}``: fields that replace the section's for one case."""


def case_config(section: Mapping[str, Any] | None, case: int, world: World | None = None) -> PRMConfig:
    """The planner settings of ``case``: the ``path`` section's fields with ``path.per_case[case]``'s over them.

    Raises :class:`RegistryError` naming the key for a ``per_case`` entry that is not a mapping of PRM fields, and,
    given ``world``, for an index the world lacks."""
    sec = dict(section or {})
    per = per_case_settings(sec.pop(PER_CASE_KEY, None), world)
    over = per.get(int(case), {})
    check_keys(sec, field_names(PRMConfig), "path")
    return PRMConfig(**{**sec, **over})


def per_case_settings(per: Any, world: World | None = None) -> dict[int, dict[str, Any]]:
    """``path.per_case`` checked: case index (an int, or its string from a YAML key) -> a mapping of PRM fields."""
    if per is None:
        return {}
    if not isinstance(per, Mapping):
        raise RegistryError(f"path.{PER_CASE_KEY}={per!r}: give a mapping of case index -> path fields, "
                            f"e.g. {{2: {{samples: 1200}}}}")
    out = {}
    for k, v in per.items():
        where = f"path.{PER_CASE_KEY}.{k}"
        try:
            c = int(k)
        except (TypeError, ValueError):
            c = None
        if isinstance(k, bool) or c is None or c < 0 or str(c) != str(k).strip():
            raise RegistryError(f"{where}: '{k}' is not a case index (0, 1, ...)")
        if world is not None and c >= len(world.cases):
            raise RegistryError(f"{where}: case {c} does not exist in world '{world.name}' "
                                f"(it has {len(world.cases)}: 0..{len(world.cases) - 1})")
        if not isinstance(v, Mapping):
            raise RegistryError(f"{where}={v!r}: give a mapping of path fields, e.g. {{samples: 1200}}")
        check_keys(v, field_names(PRMConfig), where)
        out[c] = dict(v)
    return out


def plan_path(world: World, case: Case, cfg: PRMConfig = PRMConfig()) -> tuple[GuidingPath, list[torch.Tensor]]:
    """Plan the guide for ``case``.

    Returns:
        The guiding path (on the world's device) and, per leg, its alternative shortened paths.
    """
    geo = world.geometry.to("cpu")
    g = torch.Generator().manual_seed(cfg.seed)
    lo, hi = torch.tensor(world.bounds_min), torch.tensor(world.bounds_max)
    via = [torch.tensor(v) for v in cfg.via]
    points = [torch.tensor(case.start), *via, *(torch.tensor(w) for w in case.waypoints), torch.tensor(case.goal)]
    names = ["start", *(f"via point {j}" for j in range(len(via))),
             *(f"waypoint {j + 1}" for j in range(len(case.waypoints))), "goal"]
    for p, what in zip(points, names):
        at = [round(x, 4) for x in p.tolist()]
        if bool(((p < lo) | (p > hi)).any()):
            raise PathError(f"{world.name}/{case.name}: the {what} {at} lies outside the world's bounds "
                            f"{lo.tolist()} .. {hi.tolist()}")
        d = float(geo.sdf(p[None])[0])
        if d < cfg.clearance:
            raise PathError(f"{world.name}/{case.name}: the {what} {at} is {d:.3f} m from an obstacle, "
                            f"less than the planning clearance {cfg.clearance} m")
    verts, legs, target_s, total = [points[0]], [], [], 0.0
    for i, (a, b) in enumerate(zip(points, points[1:])):
        alts = _plan_leg(geo, a, b, lo, hi, cfg, g, f"{world.name}/{case.name} leg {i} ({a.tolist()} -> {b.tolist()})")
        legs.append(alts)
        best = alts[0]
        verts += list(best[1:])
        total += float((best[1:] - best[:-1]).norm(dim=-1).sum())
        if i >= len(via):  # a via point is passed, not a target: target_s holds the waypoints and the goal
            target_s.append(total)
    path = GuidingPath(torch.stack(verts).float(), torch.tensor(target_s))
    return path.to(world.geometry.device), legs


def cached_path(world: World, case: Case, cfg: PRMConfig = PRMConfig(), cache_dir: str | None = None) -> GuidingPath:
    """:func:`plan_path` through an on-disk cache keyed by the world's geometry, the case and ``cfg``."""
    root = Path(cache_dir or os.environ.get("PAFL_CACHE", Path.home() / ".cache" / "pafl")) / "paths"
    h = hashlib.sha256(world.geometry.digest().encode())
    fields = {k: v for k, v in asdict(cfg).items() if not (k == "via" and not v)}  # keys from before via stay valid
    h.update(json.dumps([CACHE_VERSION, asdict(case), fields, world.bounds_min, world.bounds_max],
                        default=str).encode())
    f = root / f"{world.name}-{case.name}-{h.hexdigest()[:16]}.pt"
    if f.is_file():
        cached = _read_cache(f)
        if cached is not None:
            return cached.to(world.geometry.device)
    path, _ = plan_path(world, case, cfg)
    root.mkdir(parents=True, exist_ok=True)
    tmp = f.with_suffix(f".{os.getpid()}.tmp")  # unique per process; the rename is atomic
    torch.save({"vertices": path.vertices.cpu(), "target_s": path.target_s.cpu()}, tmp)
    tmp.replace(f)
    return path


def _read_cache(f: Path) -> GuidingPath | None:
    """A cached path, or None (with a warning naming the file) when the file is damaged: it is planned again."""
    from pafl.checkpoints import CheckpointError, load_checkpoint

    try:
        d = load_checkpoint(f)
        return GuidingPath(d["vertices"], d["target_s"])
    except (CheckpointError, KeyError, TypeError, ValueError, IndexError, RuntimeError):
        print(f"pafl: warning: guiding-path cache file {f} is damaged; planning the path again", file=sys.stderr)
        return None


# ---------------------------------------------------------------------- one leg
def _plan_leg(geo: Geometry, a: torch.Tensor, b: torch.Tensor, lo: torch.Tensor, hi: torch.Tensor,
              cfg: PRMConfig, g: torch.Generator, what: str) -> list[torch.Tensor]:
    if bool(geo.segment_clear(a[None], b[None], cfg.clearance)[0]):
        return [torch.stack((a, b))]
    n, ratio = cfg.samples, cfg.ellipse_ratio
    for _ in range(cfg.attempts):
        free = _sample_free(geo, a, b, lo, hi, n, ratio, cfg.minor_margin, cfg.clearance, g)
        nodes = torch.cat((a[None], b[None], free))
        adj = _roadmap(geo, nodes, cfg)
        paths = _distinct_paths(geo, nodes, adj, cfg)
        if paths:
            short = [_shorten(geo, p, cfg.clearance, cfg.shorten_rounds, cfg.shorten_spacing) for p in paths]
            lengths = torch.tensor([float((p[1:] - p[:-1]).norm(dim=-1).sum()) for p in short])
            order = lengths.argsort()
            keep = [short[i] for i in order if lengths[i] <= cfg.max_ratio * lengths[order[0]]]
            return keep
        n, ratio = 2 * n, ratio * 1.6
    raise PathError(f"{what}: no collision-free path with clearance {cfg.clearance} m after "
                    f"{cfg.attempts} attempts (up to {n // 2} samples); is the goal reachable?")


def _sample_free(geo: Geometry, a: torch.Tensor, b: torch.Tensor, lo: torch.Tensor, hi: torch.Tensor, n: int,
                 ratio: float, margin: float, clearance: float, g: torch.Generator) -> torch.Tensor:
    """Up to ``n`` free points uniformly in the prolate ellipsoid with foci a, b, clipped to bounds."""
    c, d = 0.5 * (a + b), (b - a).norm()
    major = 0.5 * ratio * d
    minor = torch.sqrt((major**2 - (0.5 * d) ** 2).clamp(min=1e-6)) + margin
    ex = (b - a) / d
    helper = torch.tensor([0.0, 0.0, 1.0]) if abs(float(ex[2])) < 0.9 else torch.tensor([1.0, 0.0, 0.0])
    ey = torch.linalg.cross(ex, helper)
    ey = ey / ey.norm()
    ez = torch.linalg.cross(ex, ey)
    out = []
    for _ in range(20):
        u = torch.randn(8 * n, 3, generator=g)
        u = u / u.norm(dim=-1, keepdim=True) * torch.rand(8 * n, 1, generator=g) ** (1 / 3)
        pts = c + u[:, :1] * major * ex + u[:, 1:2] * minor * ey + u[:, 2:] * minor * ez
        inside = ((pts >= lo + clearance) & (pts <= hi - clearance)).all(-1)
        pts = pts[inside]
        pts = pts[geo.sdf(pts) >= clearance]
        out.append(pts)
        if sum(len(o) for o in out) >= n:
            break
    return torch.cat(out)[:n]


def _roadmap(geo: Geometry, nodes: torch.Tensor, cfg: PRMConfig) -> list[dict[int, float]]:
    """k-nearest-neighbour graph with collision-free straight edges (symmetric)."""
    dist = torch.cdist(nodes, nodes)
    k = min(cfg.neighbours + 1, len(nodes))
    nn = dist.topk(k, largest=False).indices[:, 1:]
    i = torch.arange(len(nodes))[:, None].expand_as(nn).reshape(-1)
    j = nn.reshape(-1)
    ok = geo.segment_clear(nodes[i], nodes[j], cfg.clearance)
    adj: list[dict[int, float]] = [{} for _ in range(len(nodes))]
    for u, v, good in zip(i.tolist(), j.tolist(), ok.tolist()):
        if good:
            w = float(dist[u, v])
            adj[u][v] = w
            adj[v][u] = w
    return adj


def _dijkstra(adj: list[dict[int, float]], banned: set[int], src: int = 0, dst: int = 1) -> list[int] | None:
    best = {src: 0.0}
    prev: dict[int, int] = {}
    heap = [(0.0, src)]
    while heap:
        d, u = heapq.heappop(heap)
        if u == dst:
            out = [dst]
            while out[-1] != src:
                out.append(prev[out[-1]])
            return out[::-1]
        if d > best.get(u, float("inf")):
            continue
        for v, w in adj[u].items():
            if v in banned:
                continue
            nd = d + w
            if nd < best.get(v, float("inf")):
                best[v], prev[v] = nd, u
                heapq.heappush(heap, (nd, v))
    return None


def _distinct_paths(geo: Geometry, nodes: torch.Tensor, adj: list[dict[int, float]],
                    cfg: PRMConfig) -> list[torch.Tensor]:
    clearance = geo.sdf(nodes)
    banned: set[int] = set()
    paths = []
    for _ in range(cfg.alternatives):
        idx = _dijkstra(adj, banned)
        if idx is None:
            break
        paths.append(nodes[idx])
        inner = idx[1:-1]
        if not inner:
            break
        banned.add(min(inner, key=lambda n: float(clearance[n])))
    return paths


def _shorten(geo: Geometry, path: torch.Tensor, clearance: float, rounds: int = 3,
             spacing: float = 0.2) -> torch.Tensor:
    """Greedy line-of-sight shortening, repeated on the path subdivided every ``spacing`` m so that
    vertices can slide along the edges (the path tightens around obstacles, not only at nodes)."""
    for _ in range(rounds):
        path = _line_of_sight(geo, _subdivide(path, spacing), clearance)
    return path


def _subdivide(path: torch.Tensor, spacing: float) -> torch.Tensor:
    pts = [path[:1]]
    for a, b in zip(path[:-1], path[1:]):
        n = max(1, int(torch.ceil((b - a).norm() / spacing)))
        t = torch.arange(1, n + 1, dtype=path.dtype)[:, None] / n
        pts.append(a + t * (b - a))
    return torch.cat(pts)


def _line_of_sight(geo: Geometry, path: torch.Tensor, clearance: float) -> torch.Tensor:
    """From each kept vertex jump to the farthest vertex it sees."""
    keep, i = [0], 0
    while i < len(path) - 1:
        ahead = path[i + 1 :]
        ok = geo.segment_clear(path[i].expand_as(ahead), ahead, clearance)
        ok[0] = True  # the roadmap edge itself is clear
        i = i + 1 + int(torch.nonzero(ok).max())
        keep.append(i)
    return path[keep]
