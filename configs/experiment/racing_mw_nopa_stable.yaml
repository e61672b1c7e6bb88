# @package _global_
# The shipped Racing MW k_pa = 0 teacher (assets/racing_mw_nopa, iteration 2950) trained on as racing_mw_teacher_stable
# does. Shipped as assets/racing_mw_nopa_stable.
defaults:
  - racing_mw_nopa
  - _stable_updates
  - _self_
run_name: racing_mw_nopa_stable
train:
  resume: assets/racing_mw_nopa/model_2950.pt
  max_iterations: 400
