# @package _global_
# Columns PA teacher with path starts already flying along the path (curriculum.speed, as office_teacher.yaml):
# the first of two stages; columns_teacher_speed_fast.yaml is the second. Stops at the success rule of
# _stable_updates (every case from iteration 100 in the first run, docs/results.md).
defaults:
  - columns_teacher
  - _self_
run_name: columns_teacher_speed
# seed 1: the shipped row's chain (assets/seeds/columns_teacher_speed_s1: both bars in 10 min 38 s alone on one
# thread); seed 0 is assets/columns_teacher_speed, seed 0 on two threads assets/attempts/columns_teacher_speed_quiet
seed: 1
curriculum: {speed: 12.0}
