# @package _global_
# Office PA on the door routes, the minimum-time stages (docs/results.md, "Office along chosen doors"): from the
# office_teacher_doors run stopped by its rule, what office_teacher_fast.yaml does for the default routes: s(p)'s
# reached-distance term off, a cost per second of flight, r_pa as a penalty (baseline 1.0), the annealing restarted.
# Then office_teacher_doors_again.yaml.
defaults:
  - office_teacher_doors
  - _self_
run_name: office_teacher_doors_fast
seed: 0  # as Table I's row ran its later stages (the first stage's seed 2 is office_teacher_doors.yaml's)
train:
  resume: assets/office_teacher_doors/stage1
  max_iterations: 300
  stop_when: null
  anneal: {restart: true}
reward:
  terms:
    reached_distance: {weight: 0.0}
    time: {weight: -1.5}
    perception_aware: {params: {baseline: 1.0}}
