# @package _global_
# racing_mw_nopa_miss with a longer discount horizon: gamma 0.995 (1 / (1 - gamma) = 200 steps = 4 s at 50 Hz)
# instead of the PPO default 0.99 (2 s). Why: the split-S (the climb through the mid-floor hole to the raised gate,
# the drop through the next hole and the turn back under it to the gate below) takes about 1.8 s from the climb to
# the lower gate, during which a flight that makes it earns almost no progress (the turn), while one that stays on
# the ground storey earns progress at full speed until its miss; with a 2-s horizon the track past the split-S is
# discounted away. Seed 2 of racing_mw_nopa_miss never flew the track by 650 iterations; with this horizon it did
# at 250. Not a recipe that holds: seeds 0 and 1 did not by 650 and 450 (seed 1 had at 400 with 0.99); the horizon
# changed which seeds learn, not how many (docs/results.md, "Racing MW k_pa = 0: a longer discount horizon").
# racing_mw_nopa_horizon_fast.yaml is its minimum-time stage.
defaults:
  - racing_mw_nopa_miss
  - _self_
run_name: racing_mw_nopa_horizon
seed: 2
algo:
  algorithm: {gamma: 0.995}
