# @package _global_
# Table I's Columns k_pa = 0 teacher trained on for minimum time, as columns_teacher_fast (s(p) off; there is no
# r_pa to change): from the shipped columns_nopa_all (model_350). pafl-table1 --train runs it as columns_nopa's last
# stage. docs/results.md, "Flight time: a second stage that pays nothing for time spent".
defaults:
  - columns_nopa
  - _self_
run_name: columns_nopa_fast
train:
  resume: assets/columns_nopa_all/model_350.pt
  max_iterations: 350
  stop_when: null
reward:
  terms:
    reached_distance: {weight: 0.0}
