"""Import every built-in component module so that its ``register`` decorators run."""

from pafl import curricula, dynamics, rewards, worlds  # noqa: F401
from pafl.worlds import forest  # noqa: F401
