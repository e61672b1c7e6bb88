"""The classical baseline of Table I: a minimum-time point-mass planner with the full map, and a tracking
controller flying its trajectory at 50 Hz with collective thrust + body rates (docs/classical.md)."""

from pafl.classical.controller import GeometricController, Reference
from pafl.classical.planner import PlanError, PlannerConfig, PMMPlanner, Route, Trajectory
from pafl.classical.policy import ClassicalPolicy, policy_loader

__all__ = ["ClassicalPolicy", "GeometricController", "PMMPlanner", "PlanError", "PlannerConfig", "Reference", "Route",
           "Trajectory", "policy_loader"]
