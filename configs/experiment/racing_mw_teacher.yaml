# @package _global_
# The perception-aware teacher on Racing MW (7 gates, two storeys), k_pa = 0.1 (Table I last row).
# The ablation (Table III) is experiment=racing_mw_nopa; `make ablation-train` trains both, `make ablation` distils
# students from the shipped ones. Table I's rows: pafl-train recipe=racing_mw/teacher_pa, recipe=racing_mw/state_nonpa.
defaults:
  - override /world: racing_mw
  - override /quad: planner
  - override /reward: pa_racing_mw
  - override /curriculum: path_starts
run_name: racing_mw_teacher
num_envs: 1024
curriculum: {fraction: 0.8, min_fraction: 0.2, window: 1000}
# Deterministic success varies between neighbouring checkpoints (PA: 0-90 % of 20 validation flights over 1000-1999):
# keep the best saved one from iteration 1000 on validation starts (pafl.training.select_checkpoint).
# Not the stabilised settings of the other Table I teachers (_stable_ppo): with them (std cap, annealed KL and
# entropy, 2048 envs) Racing MW validated at 0 % at all 61 checkpoints of 1500 iterations, never finishing the
# track from the case start (git show 41dcc0e:docs/results.md, "Teachers shipped").
train: {max_iterations: 2000, select_from: 1000, evaluate: true}
