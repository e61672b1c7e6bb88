# @package _global_
# Table I's Racing k_pa = 0 teacher trained on for minimum time, as columns_nopa_fast (s(p) off): from the shipped
# racing_nopa (model_200). pafl-table1 --train runs it as racing_nopa's last stage. docs/results.md, "Flight time:
# a last stage that pays nothing for time spent".
defaults:
  - racing_nopa
  - _self_
run_name: racing_nopa_fast
train:
  resume: assets/racing_nopa/model_200.pt
  max_iterations: 250
  stop_when: null
reward:
  terms:
    reached_distance: {weight: 0.0}
