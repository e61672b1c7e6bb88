# @package _global_
# office_nopa_routes_fast.yaml run again from its newest checkpoint with twice the cost per second of flight (as
# office_nopa_doors_again.yaml); each later run: train.resume=<the run before>.
defaults:
  - office_nopa_routes_fast
  - _self_
run_name: office_nopa_routes_again
train:
  resume: assets/office_nopa_routes/stage2
reward:
  terms:
    time: {weight: -3.0}
