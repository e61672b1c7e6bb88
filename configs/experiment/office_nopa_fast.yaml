# @package _global_
# Office k_pa = 0 teacher, a minimum-time last stage: on from Table I's k_pa = 0 row
# (assets/office_nopa_stable, model_1575) with s(p)'s reached-distance term off, a cost per second of
# flight and the annealing restarted (the recipe of racing_nopa_fast.yaml), with moving path starts.
defaults:
  - office_nopa
  - _self_
run_name: office_nopa_fast
train:
  resume: assets/office_nopa_stable/model_1575.pt
  max_iterations: 300
  stop_when: null
  anneal: {restart: true}
reward:
  terms:
    reached_distance: {weight: 0.0}
    time: {weight: -1.5}
