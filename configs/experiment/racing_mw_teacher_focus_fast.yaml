# @package _global_
# The second stage of racing_mw_teacher_focus.yaml: racing_mw_teacher_speed_fast's minimum-time reward (s(p)'s
# reached-distance term off, a cost per second of flight, r_pa as a penalty, the annealing restarted) with the
# focused starts kept, stopped once both bars hold (the time bar in the rule). Default resume: the shipped first
# stage (assets/racing_mw_teacher_focus); pass train.resume=<run dir> to chain a fresh one.
defaults:
  - racing_mw_teacher_speed_fast
  - _self_
run_name: racing_mw_teacher_focus_fast
curriculum: {focus: 0.5}
train:
  resume: assets/racing_mw_teacher_focus/model_475.pt
  stop_when: {success: 0.95, checkpoints: 5, time_over_pmm: 1.25}
