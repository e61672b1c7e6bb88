# @package _global_
# The shipped Racing MW k_pa = 0 teacher (assets/racing_mw_nopa, iteration 2950) trained on as racing_mw_teacher_stable
# does (std cap, small KL target, stopping rule). Shipped as assets/racing_mw_nopa_stable.
defaults:
  - racing_mw_teacher_stable
run_name: racing_mw_nopa_stable
eval: {paper: state_nonpa}
reward:
  terms:
    perception_aware: {weight: 0.0}
train:
  resume: assets/racing_mw_nopa/model_2950.pt
