"""Curricula: registered strategies that change where episodes start as training succeeds, and the case
samplers of multi-case envs."""

from pafl.curricula.cases import BalancedCases, CaseSampler, UniformCases
from pafl.curricula.strategies import Curriculum, NoCurriculum, PathStarts

__all__ = ["BalancedCases", "CaseSampler", "Curriculum", "NoCurriculum", "PathStarts", "UniformCases"]
