# @package _global_
# The second stage of columns_teacher_speed.yaml: columns_teacher_fast's minimum-time reward (s(p)'s
# reached-distance term off, r_pa in its penalty form) with the moving starts kept, the annealing restarted, and
# the stopping rule reading the time bar too. Default resume: the shipped row's first stage (seed 1,
# assets/seeds/columns_teacher_speed_s1/stage1; seed 0's is assets/columns_teacher_speed/model_200.pt); pass
# train.resume=<run dir> to chain a fresh first stage. Table I's Columns PA row was this stage (seed 1, 300)
# until 2026-12-18; it is now columns_teacher_paths.yaml (one stage, per-case guiding paths).
defaults:
  - columns_teacher_fast
  - _self_
run_name: columns_teacher_speed_fast
seed: 1
curriculum: {speed: 12.0}
train:
  resume: assets/seeds/columns_teacher_speed_s1/stage1/model_200.pt
  max_iterations: 500
  anneal: {restart: true}
  stop_when: {success: 0.95, checkpoints: 5, time_over_pmm: 1.25}
