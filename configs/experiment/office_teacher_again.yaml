# @package _global_
# Office PA teacher, the minimum-time stage trained on again: office_teacher_fast from Table I's Office PA row before
# (assets/office_teacher_fast, model_600) with the cost per second of flight doubled (time -3.0; the penalty form of
# r_pa adds about 1.5 per second more) and the annealing restarted, 300 iterations. Run it, then again from each
# run's dir (train.resume=<run dir>): each run restarts the annealing, and each brought Office case 2 (the one Office
# case whose collision-free plan is under its time bar) down by 0.03-0.09 x PMM in validation (docs/results.md, "Office: the
# minimum-time stage trained on again"). pafl-table1 --train runs it once, after office_teacher_fast.
defaults:
  - office_teacher_fast
  - _self_
run_name: office_teacher_again
train:
  resume: assets/office_teacher_fast/model_600.pt
reward:
  terms:
    time: {weight: -3.0}
