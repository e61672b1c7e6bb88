# @package _global_
# Table I teacher for Office: one perception-aware policy for all four cases (env.cases: all), stabilised PPO
# (_stable_updates.yaml, _stable_ppo.yaml). Table I's rows: pafl-train recipe=office/teacher_pa, recipe=office/state_nonpa.
defaults:
  - _stable_updates
  - _stable_ppo
  - override /world: office
  - override /quad: planner
  - override /reward: pa
  - override /curriculum: path_starts
  - _self_
run_name: office_teacher
env: {cases: all, obs_frame: case_rel}  # walls and doors: position stays in the world frame
# Path starts already flying along the path (0-12 m/s): from the case start the teacher reaches case 1's last door
# (D4, 1.0 m wide, a right turn after the north-east room) at speed, a state its hover starts never showed it; with
# hover starts 4 of 5 runs from scratch never learned case 1 (docs/findings.md).
curriculum: {speed: 12.0}
train: {max_iterations: 901}
