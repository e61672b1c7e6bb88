# @package _global_
# office_teacher_doors_fast.yaml run again from its newest checkpoint with twice the cost per second of flight (the
# form office_teacher_again.yaml gives the default routes); each later run: train.resume=<the run before>.
defaults:
  - office_teacher_doors_fast
  - _self_
run_name: office_teacher_doors_again
train:
  resume: assets/office_teacher_doors/stage2
reward:
  terms:
    time: {weight: -3.0}
