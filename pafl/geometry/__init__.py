"""Batched geometry of a world's primitives: the one module behind collisions, the guiding-path
planner, the visibility point γ(t) and (later) the depth camera."""

from pafl.geometry.primitives import Geometry

__all__ = ["Geometry"]
