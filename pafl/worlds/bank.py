"""Drawn worlds: a bank of procedural layouts, one drawn per env at every reset.

``world=drawn_forest`` (``configs/world/``) builds a :class:`LayoutBank`: the layouts of one split of a
family's seeds (``world.splits``: train, val, test, disjoint ranges), each drawn by the registered family
(:mod:`pafl.worlds.families`) from its own seed, with its cases and their guiding paths (planned once per layout
with ``world.path`` and cached on disk by the layout's geometry digest, :func:`pafl.path.prm.cached_path`).

A bank is a :class:`World` whose cases are every (layout, case) pair: a multi-case env over all of them draws a
pair at every reset (so a new layout), and ``case_layout`` tells the geometry queries, the depth camera and the
range ring which layout's primitives each env sees (one batched call for all envs, :meth:`Geometry.stack`).
``case_group`` (the case's index within its layout) is what curricula and statistics pool.

A draw that leaves no room for a case, or whose goal no guiding path reaches, is drawn again from the next
sub-seed and counted (``redraws``); ``world.max_redraws`` failed draws of one seed are an error naming it.
"""

from __future__ import annotations

import copy
import dataclasses
import json
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import torch
from tqdm import tqdm

from pafl.curricula import CaseSampler
from pafl.geometry import Geometry
from pafl.path.guide import GuidingPath
from pafl.path.prm import PathError, PRMConfig, cached_path
from pafl.registry import CASE_SAMPLERS, GENERATORS, WORLDS, RegistryError, check_keys, field_names
from pafl.worlds.families import NoRoom
from pafl.worlds.world import Case, World

SPLITS = ("train", "val", "test")
_BANKS: dict[str, LayoutBank] = {}  # built banks of this process, by their settings


@dataclass
class LayoutBank(World):
    """The layouts of one split of a family (see the module docstring).

    Attributes:
        family: the family's registered name. split: train, val or test.
        first_seed, count: the split's seeds are ``first_seed .. first_seed + count - 1``, one layout each.
        layouts: each layout as its own :class:`World`.
        case_layout, case_group: per bank case, its layout index and its index within the layout.
        case_paths: per bank case, its guiding path.
        redraws: draws that were rejected (no room for a case, or no path) and drawn again.
    """

    family: str = ""
    split: str = "train"
    first_seed: int = 0
    count: int = 0
    layouts: list[World] = field(default_factory=list, repr=False)
    case_layout: list[int] = field(default_factory=list, repr=False)
    case_group: list[int] = field(default_factory=list, repr=False)
    case_paths: list[GuidingPath] = field(default_factory=list, repr=False)
    redraws: int = 0

    @property
    def seed_range(self) -> str:
        """``"seeds 200000-200127"``: what every table of this split prints."""
        return f"seeds {self.first_seed}-{self.first_seed + self.count - 1}"

    def describe(self) -> str:
        return (f"{self.family} {self.split} layouts: {self.count} ({self.seed_range}), {len(self.cases)} cases, "
                f"{self.redraws} redrawn")


def check_splits(splits: Any) -> dict[str, tuple[int, int]]:
    """``world.splits`` -> ``{split: (first seed, count)}``, each a non-empty range, pairwise disjoint."""
    if not isinstance(splits, Mapping) or set(splits) != set(SPLITS):
        raise RegistryError(f"world.splits={splits!r}: give {{train: [first_seed, count], val: [...], test: [...]}}")
    out = {}
    for k in SPLITS:
        v = splits[k]
        if (not isinstance(v, (list, tuple)) or len(v) != 2 or any(isinstance(x, bool) or not isinstance(x, int)
                                                                 for x in v)):
            raise RegistryError(f"world.splits.{k}={v!r}: give [first_seed, count] (integers)")
        if v[1] < 1:
            raise RegistryError(f"world.splits.{k}={list(v)}: a bank of {v[1]} layouts; give a count >= 1")
        if v[0] < 0:
            raise RegistryError(f"world.splits.{k}={list(v)}: seeds must be >= 0")
        out[k] = (int(v[0]), int(v[1]))
    for i, a in enumerate(SPLITS):
        for b in SPLITS[i + 1:]:
            (s0, n0), (s1, n1) = out[a], out[b]
            if s0 < s1 + n1 and s1 < s0 + n0:
                raise RegistryError(f"world.splits: the {b} seeds {s1}..{s1 + n1 - 1} overlap the {a} seeds "
                                    f"{s0}..{s0 + n0 - 1}; the splits must be disjoint (a test layout is never "
                                    "trained on)")
    return out


def doorway_via(world: World, case: Case) -> tuple[tuple[float, float, float], ...]:
    """The doorway centres a case's guiding path passes (a world with rooms; the first simple route), at the height
    of the case, inside the opening."""
    if not world.rooms:
        return ()
    a, b = world.room_of(case.start), world.room_of(case.goal)
    if a is None or b is None or a is b:
        return ()
    route = min(world.routes(a.name, b.name), key=len)
    z = 0.5 * (case.start[2] + case.goal[2])
    return tuple((0.5 * (d.lo[0] + d.hi[0]), 0.5 * (d.lo[1] + d.hi[1]),
                  float(np.clip(z, d.lo[2] + 0.5, d.hi[2] - 0.5))) for d in route)


ROUTE_AROUND = ("all", "structure")


def route_world(world: World, around: str) -> World:
    """The world a guiding path is planned in: ``world`` itself (``all``), or its ``structure`` alone (walls, floor
    and roof: the path crosses the furniture, which teacher and student must then see to avoid)."""
    if around == "all":
        return world
    if world.structure is None:
        raise RegistryError(f"world.route_around=structure: {world.name} does not tell its structure from the rest "
                            f"(a family that sets World.structure, e.g. office_rooms)")
    return dataclasses.replace(world, geometry=world.structure, _bounds_cache={})


def _draw(name: str, params: dict, seed: int, prm: dict, max_redraws: int,
          around: str = "all") -> tuple[World, list[GuidingPath], int]:
    """Layout ``seed``: the first of its sub-seed draws that leaves room for every case and a path to every goal."""
    fn = GENERATORS.get(name)
    why = ""
    for attempt in range(max_redraws):
        rng = np.random.default_rng([seed, attempt])
        try:
            world = fn(rng, **params)
            world.name = f"{name}-{seed}"
            plan = route_world(world, around)
            paths = [cached_path(plan, c, PRMConfig(**prm, via=doorway_via(world, c))) for c in world.cases]
        except (NoRoom, PathError) as e:
            why = str(e)
            continue
        return world, paths, attempt
    raise RegistryError(f"world.family ({name}): layout seed {seed}: none of world.max_redraws={max_redraws} draws "
                        f"left room for every case with a guiding path to its goal; the last: {why}")


@WORLDS.register("drawn")
def drawn_world(family: Mapping[str, Any], splits: Mapping[str, Any], split: str = "train", max_redraws: int = 20,
                path: Mapping[str, Any] | None = None, route_around: str = "all", device: str = "cpu") -> LayoutBank:
    """A bank of drawn layouts (see the module docstring).

    Args:
        family: ``{name: <registered world generator>, **params}``.
        splits: ``{train: [first_seed, count], val: [...], test: [...]}``, disjoint.
        split: which split's layouts this bank holds.
        max_redraws: draws per seed before a layout that leaves no room for a case (or no path) is an error.
        path: guiding-path planner settings (:class:`pafl.path.prm.PRMConfig` fields) for every layout.
        route_around: ``all`` (the guiding paths keep clear of every obstacle) or ``structure`` (of the layout's
            walls, floor and roof only, :func:`route_world`).
    """
    if not isinstance(family, Mapping) or "name" not in family:
        raise RegistryError(f"world.family={family!r}: give {{name: <world generator>, ...}}; registered: "
                            f"{', '.join(GENERATORS.names())}")
    name, params = GENERATORS.check_section(family, "world.family", provided=("rng",))
    ranges = check_splits(splits)
    if split not in SPLITS:
        raise RegistryError(f"world.split={split!r}: choose from {', '.join(SPLITS)}")
    if isinstance(max_redraws, bool) or not isinstance(max_redraws, int) or max_redraws < 1:
        raise RegistryError(f"world.max_redraws={max_redraws!r}: give an integer >= 1")
    prm = dict(path or {})
    check_keys(prm, field_names(PRMConfig) - {"via"}, "world.path")
    if route_around not in ROUTE_AROUND:
        raise RegistryError(f"world.route_around={route_around!r}: choose from {', '.join(ROUTE_AROUND)}")
    try:  # the family's own parameter checks, before any layout is planned
        route_world(GENERATORS.get(name)(np.random.default_rng([ranges[split][0], 0]), **params), route_around)
    except NoRoom:
        pass  # that draw is redrawn like any other
    key = json.dumps([name, params, ranges[split], max_redraws, prm, route_around], sort_keys=True, default=str)
    if key not in _BANKS:
        _BANKS[key] = _build(name, params, split, ranges[split], max_redraws, prm, route_around)
    bank = _BANKS[key]
    if str(device) == "cpu":
        return bank
    return dataclasses.replace(bank, geometry=bank.geometry.to(device),
                               case_paths=[p.to(device) for p in bank.case_paths])


def _build(name: str, params: dict, split: str, seeds: tuple[int, int], max_redraws: int, prm: dict,
           around: str = "all") -> LayoutBank:
    first, count = seeds
    layouts, paths, redraws = [], [], 0
    bar = tqdm(range(first, first + count), desc=f"drawing {name} {split} layouts", file=sys.stderr,
               disable=count < 16, leave=False, mininterval=2.0)
    for seed in bar:
        world, p, again = _draw(name, params, seed, prm, max_redraws, around)
        layouts.append(world)
        paths.append(p)
        redraws += again
    lo, hi = layouts[0].bounds_min, layouts[0].bounds_max
    for w in layouts:
        if (w.bounds_min, w.bounds_max) != (lo, hi):
            raise RegistryError(f"world.family ({name}): layouts of one bank must share their bounds; {w.name} has "
                                f"{w.bounds_min}..{w.bounds_max}, the first {lo}..{hi}")
    cases, case_layout, case_group, case_paths = [], [], [], []
    for i, (w, ps) in enumerate(zip(layouts, paths)):
        for k, (c, pth) in enumerate(zip(w.cases, ps)):
            cases.append(Case(f"{w.name}.{c.name}", c.start, c.goal, c.waypoints, c.start_yaw, c.source, c.gates))
            case_layout.append(i)
            case_group.append(k)
            case_paths.append(pth)
    ref = layouts[0]
    return LayoutBank(name=f"{name}-{split}", geometry=Geometry.stack([w.geometry for w in layouts]), bounds_min=lo,
                      bounds_max=hi, cases=cases, waypoint_radius=ref.waypoint_radius,
                      episode_time_s=ref.episode_time_s,
                      description=f"{name}: {split} layouts {first}..{first + count - 1}",
                      source_file=f"drawn({name}, {split})", family=name, split=split, first_seed=first, count=count,
                      layouts=layouts, case_layout=case_layout, case_group=case_group, case_paths=case_paths,
                      redraws=redraws)


def bank_of(world: World) -> LayoutBank | None:
    """``world`` if it is a bank of drawn layouts, else None."""
    return world if isinstance(world, LayoutBank) else None


def split_config(cfg: Mapping[str, Any], split: str) -> dict[str, Any]:
    """A copy of ``cfg`` whose drawn world holds ``split``'s layouts."""
    out = copy.deepcopy(dict(cfg))
    out["world"] = {**out["world"], "split": split}
    return out


@CASE_SAMPLERS.register("in_order")
class InOrderCases(CaseSampler):
    """Env ``i`` of a reset of ``n`` flies slot ``i mod C``: with ``C x runs`` envs, every case of a bank is flown
    ``runs`` times (evaluation over every layout; never for training, where slots must be drawn)."""

    def sample(self, n: int, generator: torch.Generator, device: torch.device) -> torch.Tensor:
        return torch.arange(n, device=device) % self.num_cases

