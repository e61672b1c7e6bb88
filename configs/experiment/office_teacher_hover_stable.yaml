# @package _global_
# The Office PA teacher (assets/office_teacher, iteration 425: 93 % on case 0 over 100 runs per case) trained on at
# its own settings (path starts at hover, as then) with a stricter reading of the bar: 100 validation flights per case instead of 20 (20 flights
# passed policies that fly a case at 84-93 % over 100 runs: docs/results.md, "The state policies over 100 runs per
# case") and the stopping rule at 97 % instead of 95 %. Named office_teacher_stable.yaml until office_teacher
# started its path starts moving (one stage from scratch, Table I's Office PA row since): not a stage of pafl-table1
# --train any more.
# Run once (2026-12-17): the rule held at iteration 575 (9.6 min), a checkpoint that flies case 0 at 92 % over 100
# runs from the evaluation starts (assets/attempts/office_teacher_stable_onestage). Table I's Office PA row is a
# two-stage run of the same settings (rule at 95 %, then at 97 %) that flies all four cases at 100 % over 100 runs:
# assets/office_teacher_stable (docs/results.md, "Office teachers trained on with 100 validation flights per case").
defaults:
  - office_teacher
  - _self_
run_name: office_teacher_hover_stable
train:
  resume: assets/office_teacher/model_425.pt
  max_iterations: 400
  validate_runs: 100
  stop_when: {success: 0.97}
curriculum: {speed: 0.0}  # as it was run: path starts at hover (office_teacher now starts them moving)
