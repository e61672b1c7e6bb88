# @package _global_
# Ablation: the columns Table I teacher without the perception-aware reward (k_pa = 0): Table I's state_nonpa row.
defaults:
  - columns_teacher
  - _self_
run_name: columns_nopa
eval: {paper: state_nonpa}
reward:
  terms:
    perception_aware: {weight: 0.0}
