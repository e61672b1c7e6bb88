# @package _global_
# Columns PA teacher with path starts already flying along the path (curriculum.speed, as office_teacher.yaml):
# the first of two stages; columns_teacher_speed_fast.yaml is the second. Stops at the success rule of
# _stable_updates (every case from iteration 100 in the first run, docs/results.md).
defaults:
  - columns_teacher
  - _self_
run_name: columns_teacher_speed
curriculum: {speed: 12.0}
