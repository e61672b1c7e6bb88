# @package _global_
# office_teacher_routes_fast.yaml run again from its newest checkpoint with twice the cost per second of flight (as
# office_teacher_doors_again.yaml); each later run: train.resume=<the run before>.
defaults:
  - office_teacher_routes_fast
  - _self_
run_name: office_teacher_routes_again
train:
  resume: assets/office_teacher_routes/stage2
reward:
  terms:
    time: {weight: -3.0}
