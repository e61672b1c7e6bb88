# @package _global_
# The Racing MW PA teacher from scratch in one command: racing_mw_teacher (1024 envs, path starts 0.8 -> 0.2 of the
# resets) with the update-size settings of the other Table I teachers (_stable_updates: std cap, annealed KL target
# and entropy bonus, validation every 25 iterations, the stopping rule) and path starts already flying along the
# path at 0-15 m/s (curriculum.speed). The first run jumped from 0 to 100 % validation at iteration 750 and the rule
# held at 850 (31.4 min, one thread beside other runs): assets/racing_mw_teacher_speed, docs/results.md, "Moving path
# starts". From scratch on _stable_ppo (2048 envs, 3 epochs, the case frame) with hover starts Racing MW validated
# 0 % at every checkpoint of 1500 iterations (assets/attempts/racing_mw_stable_ppo); this file with speed 0 flew 0 %
# to iteration 999 (assets/attempts/racing_mw_hover_control). The k_pa = 0 form, racing_mw_nopa_speed, did not learn
# the track by iteration 925 (assets/attempts/racing_mw_nopa_speed): one run in two, not yet a recipe that holds.
defaults:
  - racing_mw_teacher
  - _stable_updates
  - _self_
run_name: racing_mw_teacher_speed
curriculum: {speed: 15.0}
train: {max_iterations: 1400}
