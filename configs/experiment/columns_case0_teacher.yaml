# @package _global_
# The perception-aware teacher on Columns case 0 only, with the planner's drone (the showcase; the shipped
# assets/demo/columns_teacher). The Table I teacher for every Columns case is experiment=columns_teacher.
defaults:
  - override /world: columns
  - override /quad: planner
  - override /reward: pa
  - override /curriculum: path_starts
run_name: columns_case0_teacher
num_envs: 1024
env: {case: 0}
train: {max_iterations: 501}   # iterations 0..500, ~12 min here; model_500.pt is the shipped teacher
