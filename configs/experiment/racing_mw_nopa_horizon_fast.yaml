# @package _global_
# The minimum-time stage after racing_mw_nopa_horizon.yaml: racing_mw_nopa_miss_fast unchanged (the PPO default
# gamma 0.99 again), from the horizon run's first stage. The longer horizon is for learning the split-S only: kept in
# this stage (gamma 0.995) the same 150 + 400 iterations came down to 1.38 x PMM, with 0.99 to 1.28 x
# (assets/attempts/racing_mw_nopa_horizon_fast995, assets/seeds/racing_mw_nopa_horizon_s2/stage3). Run it, then
# twice more from the previous run dir with train.max_iterations=400 (the annealing restarted each time; the rule
# with the time bar): seed 2 met both bars at iteration 1000 (docs/results.md, "Racing MW k_pa = 0: a longer
# discount horizon"). Pass train.resume=<stage 1 checkpoint or run dir> (default: seed 2's first stage).
defaults:
  - racing_mw_nopa_miss_fast
  - _self_
run_name: racing_mw_nopa_horizon_fast
seed: 2
train:
  resume: assets/seeds/racing_mw_nopa_horizon_s2/stage1/model_250.pt  # seed 2's first stage
