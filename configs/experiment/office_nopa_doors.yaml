# @package _global_
# The k_pa = 0 form of office_teacher_doors.yaml (the same door routes for cases 0 and 3), as office_nopa.yaml is
# of office_teacher.yaml.
defaults:
  - office_teacher_doors
  - _self_
run_name: office_nopa_doors
seed: 0  # Table I's row (the PA file's seed 2 is its own)
eval: {paper: state_nonpa}
reward:
  terms:
    perception_aware: {weight: 0.0}
