# @package _global_
# Table I teacher for Office: one perception-aware policy for all four cases (env.cases: all), stabilised PPO
# (configs/experiment/_stable_ppo.yaml). The non-PA ablation is experiment=office_nopa.
defaults:
  - _stable_ppo
  - override /world: office
  - override /quad: planner
  - override /reward: pa
  - override /curriculum: path_starts
  - _self_
run_name: office_teacher
env: {cases: all, obs_frame: case_rel}  # walls and doors: position stays in the world frame
train: {max_iterations: 901}
