# @package _global_
# Table I teacher for Racing: one perception-aware policy for all four cases (env.cases: all), stabilised PPO
# (_stable_updates.yaml, _stable_ppo.yaml). Table I's rows: pafl-train recipe=racing/teacher_pa, recipe=racing/state_nonpa.
# r_pa in its penalty form, r_pa - 1 <= 0 (same k_pa, the same gradient in yaw; docs/rewards.md): with the paper's
# r_pa = exp(-|dpsi|), which pays up to k_pa for every step flown, the Racing PA teacher brakes in the second half of
# case 0 and flies it at 1.57 x its PMM bound (trained with baseline: 0.0); in the penalty form it flies every case
# at <= 1.22 x (Table I's row, assets/table1/racing/teacher_pa). docs/findings.md, "r_pa's penalty form".
defaults:
  - _stable_updates
  - _stable_ppo
  - override /world: racing
  - override /quad: planner
  - override /reward: pa
  - override /curriculum: path_starts
  - _self_
run_name: racing_teacher
env: {cases: all}
reward:
  terms:
    perception_aware: {params: {baseline: 1.0}}
train: {max_iterations: 901}
