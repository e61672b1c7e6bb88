"""The batched flight environment (rsl-rl VecEnv) and its Gymnasium view."""

from pafl.env.flight_env import EnvConfig, FlightEnv

__all__ = ["EnvConfig", "FlightEnv"]
