"""Curricula: registered strategies that change where episodes start as training succeeds."""

from pafl.curricula.strategies import Curriculum, NoCurriculum, PathStarts

__all__ = ["Curriculum", "NoCurriculum", "PathStarts"]
