"""Shared fixtures: a session-wide temporary path cache and the shipped worlds' guiding paths."""

from __future__ import annotations

import functools
import os
from pathlib import Path

import pytest
import torch

import pafl.components  # noqa: F401  (the tests build from every registry: every built-in first, as pafl-list does)
from pafl.path.prm import cached_path
from pafl.registry import load_plugins
from tests.helpers import prm_config, shipped_world

load_plugins()  # and the installed plugins' entries, whatever order the tests run in

if os.environ.get("PYTEST_XDIST_WORKER"):
    # `make test` runs one pytest worker per core (pytest -n 2): each worker, and the CLI subprocesses its tests
    # start, keeps to one torch thread, so that the workers share the cores instead of fighting over them.
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    torch.set_num_threads(1)


@pytest.fixture(scope="session", autouse=True)
def path_cache(tmp_path_factory) -> Path:
    """Every test plans into one temporary cache (``PAFL_CACHE``), never into ``~/.cache/pafl``."""
    root = tmp_path_factory.mktemp("pafl_cache")
    old = os.environ.get("PAFL_CACHE")
    os.environ["PAFL_CACHE"] = str(root)
    yield root
    if old is None:
        os.environ.pop("PAFL_CACHE", None)
    else:
        os.environ["PAFL_CACHE"] = old


@pytest.fixture(scope="session")
def guide(path_cache):
    """``guide(world_name, case_index)`` -> that case's guiding path, planned with the world's configured
    planner settings (what ``build_env`` uses, so the env tests hit the same cache entries)."""

    @functools.cache
    def get(name: str, case: int = 0):
        w = shipped_world(name)
        return cached_path(w, w.case(case), prm_config(name, case), cache_dir=str(path_cache))

    return get
