# @package _global_
# Ablation: the Racing MW teacher without the perception-aware reward (k_pa = 0), Table III.
defaults:
  - racing_mw_teacher
run_name: racing_mw_nopa
eval: {paper: state_nonpa}
reward:
  terms:
    perception_aware: {weight: 0.0}
