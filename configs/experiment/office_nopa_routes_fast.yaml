# @package _global_
# The k_pa = 0 form of office_teacher_routes_fast.yaml (office_nopa_doors_fast.yaml's settings on the door routes of
# cases 0, 1 and 3), from the office_nopa_routes run stopped by its rule. Then office_nopa_routes_again.yaml.
defaults:
  - office_nopa_doors_fast
  - _self_
run_name: office_nopa_routes_fast
train:
  resume: assets/office_nopa_routes/stage1
path:
  per_case:
    1: {via: [[-3.0, 4.7, 1.3], [1.1, 2.0, 1.3], [4.0, -2.85, 1.3]]}  # D2, D3, D5, as office_teacher_routes.yaml
