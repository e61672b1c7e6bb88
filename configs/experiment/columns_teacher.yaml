# @package _global_
# Table I teacher for Columns: one perception-aware policy for all four cases (env.cases: all), trained with
# the stabilised PPO settings of _stable_updates.yaml and _stable_ppo.yaml (larger batches, fewer epochs, an
# annealed trust region and entropy bonus, deterministic validation at every checkpoint). Table I's rows train
# from it by their recipes: pafl-train recipe=columns/teacher_pa, recipe=columns/state_nonpa (configs/recipe/).
defaults:
  - _stable_updates
  - _stable_ppo
  - override /world: columns
  - override /quad: planner
  - override /reward: pa
  - override /curriculum: path_starts
  - _self_
run_name: columns_teacher
env: {cases: all, obs_frame: case_rel}  # Columns: the map matters (101 columns), position stays in the world frame
train: {max_iterations: 701}
