# @package _global_
# Office k_pa = 0 teacher, the minimum-time stage trained on again: office_nopa_fast from Table I's Office k_pa = 0
# row before (assets/office_nopa_fast, model_1874) with the cost per second of flight doubled (time -3.0) and the
# annealing restarted, 300 iterations. Run it, then again from each run's dir (train.resume=<run dir>; the shipped
# chain ran the later runs with reward.terms.time.weight=-6.0: docs/results.md, "Office: the minimum-time stage
# trained on again"). pafl-table1 --train runs it once, after office_nopa_fast.
defaults:
  - office_nopa_fast
  - _self_
run_name: office_nopa_again
train:
  resume: assets/office_nopa_fast/model_1874.pt
reward:
  terms:
    time: {weight: -3.0}
