# @package _global_
# racing_mw_teacher_speed without the perception-aware reward (k_pa = 0): the Racing MW non-PA teacher from scratch
# in one command.
defaults:
  - racing_mw_teacher_speed
  - _self_
run_name: racing_mw_nopa_speed
eval: {paper: state_nonpa}
reward:
  terms:
    perception_aware: {weight: 0.0}
