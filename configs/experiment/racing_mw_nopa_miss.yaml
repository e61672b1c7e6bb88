# @package _global_
# The Racing MW k_pa = 0 teacher from scratch: racing_mw_nopa_focus with a missed gate priced as a crash
# (reward.terms.missed_waypoint, -5.0 = k_obs x the crash penalty; docs/rewards.md). Why: a miss ends the episode
# like a crash but cost nothing, and the k_pa = 0 runs without the price learned to fly under the first, raised gate
# (assets/attempts/racing_mw_nopa_focus: 0 % to 675). With it, seed 0 flew gates 1-4 from the case start but not the
# split-S by 750 (assets/attempts/racing_mw_nopa_miss); seed 1 (below) flew the track from iteration 400
# (docs/results.md, "Racing MW k_pa = 0 from scratch"). It stops at the first validated checkpoint at >= 95 %
# (stop_when.checkpoints 1: seed 1's neighbours swung 70-100 % over 475-625, so five in a row came late) and hands over
# to racing_mw_nopa_miss_fast.yaml, the minimum-time second stage.
defaults:
  - racing_mw_nopa_focus
  - _self_
run_name: racing_mw_nopa_miss
seed: 1
reward:
  terms:
    missed_waypoint: {weight: -5.0}
train:
  max_iterations: 651   # also the annealing horizon (train.anneal): seed 1's shipped run was trained with 651
  stop_when: {checkpoints: 1}
