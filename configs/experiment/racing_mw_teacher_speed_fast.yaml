# @package _global_
# Racing MW PA teacher, a minimum-time last stage on the moving-start teacher trained from scratch
# (assets/racing_mw_teacher_speed/on, model_1200: 1.29 x PMM, flat over its last 150 iterations under the
# training reward): the recipe that brought Columns and Racing under the time bar -- s(p)'s reached-distance
# term off, a cost per second of flight, r_pa in its penalty form (baseline 1.0) and the annealing restarted.
defaults:
  - racing_mw_teacher_speed
  - _self_
run_name: racing_mw_teacher_speed_fast
train:
  resume: assets/racing_mw_teacher_speed/on/model_1200.pt
  max_iterations: 300
  stop_when: null
  anneal: {restart: true}
reward:
  terms:
    reached_distance: {weight: 0.0}
    time: {weight: -1.5}
    perception_aware: {params: {baseline: 1.0}}
