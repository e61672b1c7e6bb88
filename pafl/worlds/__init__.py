"""Worlds: map files of primitives, start/goal cases, and a seeded procedural forest."""

from pafl.worlds.world import Case, World, WorldError, load_world, map_path

__all__ = ["Case", "World", "WorldError", "load_world", "map_path"]
