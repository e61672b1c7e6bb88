# @package _global_
# The vision student on Columns case 0 (Table I, student column), distilled by DAgger from the shipped
# PA teacher (assets/demo/columns_teacher/model_500.pt): `pafl-vision experiment=columns_student`.
# Teacher frames -> autoencoder -> DAgger -> teacher vs student over 20 runs; ~10 min on this 2-core machine.
defaults:
  - override /world: columns
  - override /quad: planner
  - override /sensor: depth
  - override /encoder: paper_ae
  - override /distill: dagger
  - override /student: mlp
  - override /logger: none
run_name: columns_student
env: {case: 0}
# The teacher flies pitched 60-85 deg nose-down (it accelerates at ~30 m/s^2): a level camera sees the floor
# only. Tilted up 45 deg, as on racing drones, it sees the columns ahead (docs/vision.md has the comparison).
sensor:
  camera: {mount_pitch_deg: 45.0}
# Beside z, v and R(q): the gyro's body rates and the policy's own last action. Neither is privileged, and
# without them the teacher's rate commands are unpredictable off its own path (docs/vision.md, "inputs").
student:
  inputs: [velocity, rotation, body_rates, last_action]
eval: {runs_per_case: 20, cases: [0]}
