# @package _global_
# Office PA teacher, a minimum-time last stage: on from the moving-start teacher of Table I
# (assets/office_teacher_speed, model_375) with s(p)'s reached-distance term off, a cost per second of
# flight, r_pa in its penalty form (baseline 1.0, as racing_teacher.yaml trains it) and the annealing
# restarted over this run's own iterations (train.anneal.restart). The moving path starts stay on.
defaults:
  - office_teacher
  - _self_
run_name: office_teacher_fast
train:
  resume: assets/office_teacher_speed/model_375.pt
  max_iterations: 300
  stop_when: null
  anneal: {restart: true}
reward:
  terms:
    reached_distance: {weight: 0.0}
    time: {weight: -1.5}
    perception_aware: {params: {baseline: 1.0}}
