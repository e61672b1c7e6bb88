# @package _global_
# The k_pa = 0 form of office_teacher_doors_again.yaml: office_nopa_doors_fast.yaml again from its newest checkpoint
# with twice the cost per second of flight; each later run: train.resume=<the run before>.
defaults:
  - office_nopa_doors_fast
  - _self_
run_name: office_nopa_doors_again
train:
  resume: assets/office_nopa_doors/stage2
reward:
  terms:
    time: {weight: -3.0}
