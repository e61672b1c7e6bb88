# @package _global_
# racing_mw_teacher_focus with the longer discount horizon of racing_mw_nopa_horizon.yaml (gamma 0.995: 4 s at
# 50 Hz instead of 2 s) and seed 2, the seed whose run with gamma 0.99 never flew the split-S by 550 iterations
# (assets/attempts/racing_mw_teacher_focus_s2: its flights stayed on the ground storey under the climb to gate 4).
# With this horizon seed 2 flew the track from iteration 175 and met the rule at 275, seed 1 at 250 (450 with
# 0.99); seed 0, which met it at 475 with 0.99, had not flown the track by 475 with 0.995: 2 seeds of 3 either way
# (docs/results.md, "Racing MW k_pa = 0: a longer discount horizon"). Its second stage is
# racing_mw_teacher_focus_fast as it is (gamma 0.99), with train.resume=<this run dir>.
defaults:
  - racing_mw_teacher_focus
  - _self_
run_name: racing_mw_teacher_horizon
seed: 2
algo:
  algorithm: {gamma: 0.995}
