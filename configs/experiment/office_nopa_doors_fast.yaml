# @package _global_
# The k_pa = 0 form of office_teacher_doors_fast.yaml (office_nopa_fast.yaml's settings on the door routes), from
# the office_nopa_doors run stopped by its rule. Then office_nopa_doors_again.yaml.
defaults:
  - office_nopa_doors
  - _self_
run_name: office_nopa_doors_fast
train:
  resume: assets/office_nopa_doors/stage1
  max_iterations: 300
  stop_when: null
  anneal: {restart: true}
reward:
  terms:
    reached_distance: {weight: 0.0}
    time: {weight: -1.5}
