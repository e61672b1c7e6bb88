# @package _global_
# Ablation: the racing Table I teacher without the perception-aware reward (k_pa = 0): Table I's state_nonpa row.
defaults:
  - racing_teacher
  - _self_
run_name: racing_nopa
eval: {paper: state_nonpa}
reward:
  terms:
    perception_aware: {weight: 0.0}
