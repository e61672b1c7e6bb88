# @package _global_
# The perception-aware teacher on Columns case 0 with the planner's drone (Table I, first row).
defaults:
  - override /world: columns
  - override /quad: planner
  - override /reward: pa
  - override /curriculum: path_starts
run_name: columns_teacher
num_envs: 1024
env: {case: 0}
train: {max_iterations: 501}   # iterations 0..500, ~12 min here; model_500.pt is the shipped teacher
