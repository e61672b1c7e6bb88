"""Safety guards: watch the vehicle state and hand control to a state-based recovery controller.

``GUARDS`` entries take ``quad`` (the nominal model), ``world``, ``num_envs`` and ``device`` from the
caller and their own parameters from the ``guard`` config section (``configs/guard/*.yaml``).
"""

from pafl.guards import recovery  # noqa: F401  (registers "recovery")
from pafl.guards.base import REASONS, Guard, NoGuard, build_guard

__all__ = ["REASONS", "Guard", "NoGuard", "build_guard"]
