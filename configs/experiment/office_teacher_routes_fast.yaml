# @package _global_
# Office PA on the door routes of cases 0, 1 and 3, the minimum-time stage: office_teacher_doors_fast.yaml's
# settings (seed 0, s(p)'s reached-distance term off, a cost per second of flight, r_pa as a penalty, the annealing
# restarted) from the office_teacher_routes run stopped by its rule. Then office_teacher_routes_again.yaml.
defaults:
  - office_teacher_doors_fast
  - _self_
run_name: office_teacher_routes_fast
train:
  resume: assets/office_teacher_routes/stage1
path:
  per_case:
    1: {via: [[-3.0, 4.7, 1.3], [1.1, 2.0, 1.3], [4.0, -2.85, 1.3]]}  # D2, D3, D5, as office_teacher_routes.yaml
