"""Evaluation: flights per case, Table I-shaped results, point-mass bounds and trajectory plots."""
