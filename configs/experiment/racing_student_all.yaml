# @package _global_
# One vision student for all four Racing cases (Table I, student_pa row), distilled by DAgger from the shipped
# multi-case PA teacher of Table I (assets/table1/racing/teacher_pa): `pafl-vision experiment=racing_student_all`. As
# columns_student_all: depth, v, R(q), body rates, last action and the next waypoint relative to the vehicle
# (a departure from the paper's per-case students, docs/vision.md).
# The k_pa = 0 student: student.teacher=assets/table1/racing/state_nonpa/model_449.pt.
defaults:
  - columns_student
  - override /world: racing
  - _self_
run_name: racing_student_all
env: {cases: all, obs_frame: case, case_sampler: {name: uniform}}  # the teacher's frame (checked)
student:
  inputs: [velocity, rotation, body_rates, last_action, next_target]   # as columns_student_all
  collect: {num_envs: 128}
  teacher: assets/table1/racing/teacher_pa/model_225.pt
distill: {rounds: 9}                      # as columns_student_all
eval: {runs_per_case: 20, cases: all}
