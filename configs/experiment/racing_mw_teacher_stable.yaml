# @package _global_
# The shipped Racing MW PA teacher (assets/racing_mw_teacher, iteration 2650 of the old settings: std uncapped, constant
# KL target and entropy bonus) trained on with the update-size settings of the other Table I teachers
# (_stable_updates: std capped at 1.0, its learned std was 3.9-13.1; KL target 0.002 and no entropy bonus from the
# first iteration, train.anneal over 400 iterations resumed at 2650 being already at its end; validation every 25
# iterations; the stopping rule); batch and observation frame stay the checkpoint's. From scratch on the stabilised
# settings Racing MW never learned the track (assets/attempts/racing_mw_stable_ppo); resumed, it validated 95-100 %
# from its second checkpoint on (docs/results.md, "Racing MW teachers that hold still").
# Shipped as assets/racing_mw_teacher_stable.
defaults:
  - racing_mw_teacher
  - _stable_updates
  - _self_
run_name: racing_mw_teacher_stable
train:
  resume: assets/racing_mw_teacher/model_2650.pt
  max_iterations: 400
