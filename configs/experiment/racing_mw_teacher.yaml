# @package _global_
# The perception-aware teacher on Racing MW (7 gates, two storeys), k_pa = 0.1 (Table I last row), on the
# stabilised PPO settings of the other Table I teachers (configs/experiment/_stable_ppo.yaml: std cap, annealed
# trust region and entropy, 2048 envs x 32 steps, deterministic validation at every checkpoint).
# The ablation (Table III) is experiment=racing_mw_nopa; `make ablation` runs both.
# The shipped assets/racing_mw_teacher and assets/racing_mw_nopa record in their config.yaml which settings
# trained them.
defaults:
  - _stable_ppo
  - override /world: racing_mw
  - override /quad: planner
  - override /reward: pa_racing_mw
  - override /curriculum: path_starts
  - _self_
run_name: racing_mw_teacher
curriculum: {fraction: 0.8, min_fraction: 0.2, window: 1000}
# validation flies the deterministic policy at every checkpoint; selection on validation starts stays a
# safety net over the last checkpoints
train: {max_iterations: 1501, select_from: 500, evaluate: true}
