"""Sim-to-sim transfer: fly a policy under action / observation delay, model mismatch and state noise."""

from pafl.transfer.perturbations import DelayLine, Perturbations, TransferConfig, perturbations_for

__all__ = ["DelayLine", "Perturbations", "TransferConfig", "perturbations_for"]
