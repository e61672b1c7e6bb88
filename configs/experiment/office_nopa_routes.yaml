# @package _global_
# The k_pa = 0 form of office_teacher_routes.yaml (the same door routes for cases 0, 1 and 3), as
# office_nopa_doors.yaml is of office_teacher_doors.yaml.
defaults:
  - office_teacher_routes
  - _self_
run_name: office_nopa_routes
seed: 0  # as office_nopa_doors.yaml
eval: {paper: state_nonpa}
reward:
  terms:
    perception_aware: {weight: 0.0}
