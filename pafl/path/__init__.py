"""Guiding paths: the topological PRM planner and the batched path queries s(p) and γ(t)."""

from pafl.path.guide import GuidingPath
from pafl.path.prm import PathError, plan_path

__all__ = ["GuidingPath", "PathError", "plan_path"]
