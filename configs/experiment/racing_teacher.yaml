# @package _global_
# Table I teacher for Racing: one perception-aware policy for all four cases (env.cases: all), stabilised PPO
# (configs/experiment/_stable_ppo.yaml). The non-PA ablation is experiment=racing_nopa.
defaults:
  - _stable_ppo
  - override /world: racing
  - override /quad: planner
  - override /reward: pa
  - override /curriculum: path_starts
  - _self_
run_name: racing_teacher
env: {cases: all}
train: {max_iterations: 901}
