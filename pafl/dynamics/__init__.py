"""Dynamics backends behind one contract (:class:`~pafl.dynamics.base.Dynamics`)."""

from pafl.dynamics import analytic  # noqa: F401  (registers "analytic")
from pafl.dynamics.base import Dynamics, QuadParams, QuadState

__all__ = ["Dynamics", "QuadParams", "QuadState"]
