# @package _global_
# The k_pa = 0 form of columns_teacher_paths.yaml (Table I's state_nonpa row): the same per-case guiding paths,
# moving path starts and stopping rule (both bars), the perception-aware reward off.
defaults:
  - columns_teacher_paths
  - _self_
run_name: columns_nopa_paths
eval: {paper: state_nonpa}
reward:
  terms:
    perception_aware: {weight: 0.0}
