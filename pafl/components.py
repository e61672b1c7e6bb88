"""Import every built-in component module so that its ``register`` decorators run."""

from pafl import (  # noqa: F401
    classical,  # policy classical, controller geometric (casadi is imported only when planning)
    curricula,
    dynamics,
    guards,
    logging,  # loggers
    rewards,
    sensors,  # noqa: F401
    vision,  # noqa: F401  (encoders, distillers)
    worlds,
)
from pafl.dynamics import pybullet_backend  # noqa: F401  (imports pybullet only when built)
from pafl.env import observations  # noqa: F401  (the teacher's observation sets)
from pafl.worlds import bank, bench_layouts, families, forest  # noqa: F401  (drawn worlds, their families, bench)
