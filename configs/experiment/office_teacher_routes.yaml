# @package _global_
# Office PA teacher from scratch with cases 0, 1 and 3 on named door routes (docs/results.md, "Office case 1
# through three doors"): office_teacher_doors.yaml (seed 2; cases 0 and 3 through D1,D3 and D1,D5) with case 1
# through D2, D3 and D5 as well (21.6 m against the default route's 24.8 m through D2 and D4; the fastest route by
# the bound through the doorways, pafl-paths world=office --doorways). Case 2 keeps its default path (D3). Then
# office_teacher_routes_fast.yaml and office_teacher_routes_again.yaml (twice). Its k_pa = 0 form:
# office_nopa_routes.yaml.
defaults:
  - office_teacher_doors
  - _self_
run_name: office_teacher_routes
seed: 0  # Table I's row (seed 2 learnt case 1 later and flew it slower: assets/attempts/office_teacher_routes_s2)
path:
  per_case:
    1: {via: [[-3.0, 4.7, 1.3], [1.1, 2.0, 1.3], [4.0, -2.85, 1.3]]}  # D2, D3, D5 (also in the _fast files)
