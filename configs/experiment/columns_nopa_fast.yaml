# @package _global_
# Table I's Columns k_pa = 0 teacher trained on for minimum time, as columns_teacher_fast (s(p) off; there is no
# r_pa to change): from the shipped columns_nopa_all (model_350). pafl-table1 --train runs it as columns_nopa's last
# stage. docs/results.md, "Flight time: a last stage that pays nothing for time spent".
# The shipped assets/columns_nopa_fast is two runs: this file (350 iterations: assets/columns_nopa_fast/stage1),
# then 200 more from its model_699.pt with a cost per second of flight, +reward.terms.time.weight=-1.5 (the PA
# teachers' penalty-form r_pa costs about as much per step; pafl-table1 --train runs only this file).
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
