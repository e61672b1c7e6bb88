# @package _global_
# One vision student for all four Office cases (Table I, student_pa row), distilled by DAgger from the shipped
# multi-case PA teacher of Table I (assets/table1/office/teacher_pa): `pafl-vision experiment=office_student_all`. As
# columns_student_all: depth, v, R(q), body rates, last action and the next waypoint relative to the vehicle
# (a departure from the paper's per-case students, docs/vision.md).
# The k_pa = 0 student: student.teacher=assets/table1/office/state_nonpa/model_1197.pt.
defaults:
  - columns_student
  - override /world: office
  - _self_
run_name: office_student_all
env: {cases: all, obs_frame: case_rel, case_sampler: {name: uniform}}  # the teacher's frame (checked)
student:
  inputs: [velocity, rotation, body_rates, last_action, next_target]   # as columns_student_all
  collect: {num_envs: 128}
  teacher: assets/table1/office/teacher_pa/model_1447.pt
distill: {rounds: 9}                      # as columns_student_all
eval: {runs_per_case: 20, cases: all}
