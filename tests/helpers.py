"""Plain helpers shared by tests (fixtures live in conftest.py)."""

from __future__ import annotations

import functools
from pathlib import Path

import yaml

from pafl.dynamics import QuadParams
from pafl.worlds.world import MAPS_DIR, World, load_world

CONFIGS = Path(__file__).resolve().parents[1] / "configs"
SHIPPED_MAPS = sorted(p.stem for p in MAPS_DIR.glob("*.yaml"))


@functools.cache
def shipped_world(name: str) -> World:
    """A shipped map, loaded once per session (treat as read-only)."""
    return load_world(name)


def quad_params(name: str = "planner", **overrides) -> QuadParams:
    """A shipped quad model from ``configs/quad/<name>.yaml`` with field overrides."""
    d = yaml.safe_load((CONFIGS / "quad" / f"{name}.yaml").read_text())
    d.update(overrides)
    return QuadParams.from_dict(d)


@functools.cache
def composed(*overrides: str) -> dict:
    """``configs/config.yaml`` composed with ``overrides`` (cached; deep-copy before mutating)."""
    from pafl.cli.common import compose

    return compose(list(overrides))


def prm_config(world_name: str, case: int = 0):
    """The planner settings the configs give a case of a shipped world (``configs/world/<name>.yaml`` may tune
    them, ``path.per_case`` per case)."""
    from pafl.path.prm import case_config

    return case_config(composed(f"world={world_name}")["path"], case)
