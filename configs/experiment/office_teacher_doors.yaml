# @package _global_
# Office PA teacher from scratch on door routes chosen for cases 0 and 3 (docs/results.md, "Office along chosen
# doors"): office_teacher.yaml (moving path starts, stabilised PPO, the success rule) with the guiding paths of those
# cases through given door centres at flight height (path.per_case.<c>.via): case 0 through D1 and D3 (21.4 m
# against the default route's 22.8 m through D2), case 3 through D1 and D5 (17.8 m against 21.4 m through D2, D3
# and D5); cases 1 and 2 keep their default paths. Its k_pa = 0 form: office_nopa_doors.yaml.
defaults:
  - office_teacher
  - _self_
run_name: office_teacher_doors
seed: 2  # Table I's row (seed 0 never learnt case 1 in 450 iterations: assets/attempts/office_teacher_doors_s0)
path:
  per_case:
    0: {via: [[-3.0, -5.4, 1.3], [1.1, 2.0, 1.3]]}   # D1, D3
    3: {via: [[-3.0, -5.4, 1.3], [4.0, -2.85, 1.3]]}  # D1, D5
