# @package _global_
# The Racing MW k_pa = 0 teacher from scratch with focused path starts (racing_mw_teacher_focus with r_pa off).
# Its moving-start form without focus, racing_mw_nopa_speed, never flew the track by iteration 925: every flight
# from the case start missed the gate below the split-S (assets/attempts/racing_mw_nopa_speed).
defaults:
  - racing_mw_teacher_focus
  - _self_
run_name: racing_mw_nopa_focus
eval: {paper: state_nonpa}
reward:
  terms:
    perception_aware: {weight: 0.0}
