# @package _global_
# Table I's Columns k_pa = 0 teacher trained on for minimum time, as racing_nopa_fast: from the shipped
# columns_nopa_all (model_350), s(p) off, a cost per second of flight (the `time` term) and the annealing restarted
# (train.anneal.restart). pafl-table1 --train ran it as columns_nopa's last stage until the Columns rows became
# columns_teacher_paths / columns_nopa_paths (one stage each). docs/results.md, "Flight time:
# the annealing restarted".
# One run of this file (assets/attempts/columns_nopa_fast_restart): 1.22/1.16/1.33/1.21 x the PMM bounds, case 2
# over 1.25 x. Table I's row is the k_pa = 0 teacher trained from scratch with s(p) off and the time cost
# (assets/columns_nopa_timecost, three runs, commands in its docs section), which takes a faster line on case 2.
# Before the time cost and the restart, this file gave assets/columns_nopa_fast's stage1 (case 2 at 1.39 x after a
# second run).
defaults:
  - columns_nopa
  - _self_
run_name: columns_nopa_fast
train:
  resume: assets/columns_nopa_all/model_350.pt
  max_iterations: 350
  stop_when: null
  anneal: {restart: true}
reward:
  terms:
    reached_distance: {weight: 0.0}
    time: {weight: -1.5}
