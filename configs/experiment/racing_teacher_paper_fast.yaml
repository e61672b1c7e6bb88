# @package _global_
# Table I's Racing PA teacher trained on for minimum time, as columns_teacher_fast (s(p) off, r_pa as the penalty
# r_pa - 1): from the shipped racing_teacher (model_250), which flies case 0 at 1.57 x its PMM bound with the
# paper's r_pa. pafl-table1 --train runs it as racing_teacher's last stage. docs/results.md, "Flight time: a last
# stage that pays nothing for time spent".
defaults:
  - racing_teacher
  - _self_
run_name: racing_teacher_fast
train:
  resume: assets/racing_teacher/model_250.pt
  max_iterations: 250
  stop_when: null
reward:
  terms:
    reached_distance: {weight: 0.0}
    perception_aware: {params: {baseline: 1.0}}
