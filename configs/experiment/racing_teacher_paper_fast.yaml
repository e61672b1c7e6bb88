# @package _global_
# The paper-form Racing PA teacher (assets/racing_teacher, model_250: case 0 at 1.57 x its PMM bound) trained on for
# minimum time, as columns_teacher_fast (s(p) off, r_pa as the penalty r_pa - 1): case 0 came down to 1.43 x only,
# the fine-tune keeping the braking habit. Shipped as assets/racing_teacher_fast (run then as
# experiment=racing_teacher_fast, the same composed config), Table I's Racing PA row until the penalty-form teacher
# trained from scratch (racing_teacher, assets/racing_teacher_pa_penalty) replaced it. Not a stage of
# pafl-table1 --train. docs/results.md, "Flight time: a last stage that pays nothing for time spent".
defaults:
  - racing_teacher
  - _self_
run_name: racing_teacher_paper_fast
train:
  resume: assets/racing_teacher/model_250.pt
  max_iterations: 250
  stop_when: null
reward:
  terms:
    reached_distance: {weight: 0.0}
    perception_aware: {params: {baseline: 1.0}}
