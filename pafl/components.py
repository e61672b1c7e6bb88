"""Every built-in component module, imported so that its ``register`` decorators run.

The registry imports none of these (:mod:`pafl.registry`): what lists or runs every kind (``pafl-list``,
``pafl-bench``, the tests' contract checks) imports this module, then calls
:func:`pafl.registry.load_plugins` for the plugins' entries.
"""

from pafl import (  # noqa: F401
    bench,  # benchmarks env, train, backends
    classical,  # policy classical, controller geometric (casadi is imported only when planning)
    curricula,
    dynamics,
    guards,
    logging,  # loggers
    rewards,
    scaling_bench,  # benchmarks launcher, device
    sensors,  # sensors, benchmark depth
    vision,  # encoders, distillers
    worlds,
)
from pafl.dynamics import pybullet_backend  # noqa: F401  (imports pybullet only when built)
from pafl.env import actions, observations  # noqa: F401  (action maps; the teacher's observation sets)
from pafl.vision import recurrent, student  # noqa: F401  (students mlp, gru)
from pafl.worlds import bank, bench_layouts, families, forest  # noqa: F401  (drawn worlds, their families, bench)
