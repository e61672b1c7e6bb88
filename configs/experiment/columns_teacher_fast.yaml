# @package _global_
# Table I's Columns PA teacher trained on for minimum time (docs/results.md, "Flight time: a last stage that pays
# nothing for time spent"): from the shipped columns_teacher_all (model_350), two changes to the paper's
# stage reward, both removing a reward for flying longer:
# - s(p) off (k_s = 0): the paper's k_s s(p) pays up to 0.01 x 14 m per step for being far along the path,
#   whatever the speed;
# - r_pa in its penalty form (r_pa - 1 <= 0, same k_pa and the same gradient in yaw; docs/rewards.md).
# The stopping rule is off (the teacher already flies every case; this stage is about its time): a fixed number of
# iterations, validated every 25 as before. pafl-table1 --train ran it as columns_teacher's last stage until the
# Columns PA row became columns_teacher_speed's chain, then columns_teacher_paths.
# The shipped assets/columns_teacher_fast is three runs of this file: 150 iterations (stage1/model_499), 200 more from
# there (train.resume=<run>/model_499.pt train.max_iterations=200: stage2/model_698), and 100 more (model_797).
defaults:
  - columns_teacher
  - _self_
run_name: columns_teacher_fast
train:
  resume: assets/columns_teacher_all/model_350.pt
  max_iterations: 350
  stop_when: null
reward:
  terms:
    reached_distance: {weight: 0.0}
    perception_aware: {params: {baseline: 1.0}}
