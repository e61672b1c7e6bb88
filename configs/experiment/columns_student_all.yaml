# @package _global_
# One vision student for all four Columns cases (Table I, student_pa row), distilled by DAgger from the shipped
# multi-case PA teacher of Table I (assets/table1/columns/teacher_pa): `pafl-vision experiment=columns_student_all`.
# Departure from the paper (per-case students): a student that flies several cases must know where it is going,
# so beside depth, v, R(q), body rates and its last action it sees what a navigation stack gives it, the next
# waypoint (here the goal) relative to the vehicle (student.inputs next_target) -- never the obstacles or the path.
# The k_pa = 0 student: student.teacher=assets/table1/columns/state_nonpa/model_175.pt.
defaults:
  - columns_student
  - _self_
run_name: columns_student_all
env: {cases: all, obs_frame: case_rel, case_sampler: {name: uniform}}  # the teacher's frame (checked)
student:
  teacher: assets/table1/columns/teacher_pa/model_175.pt
  inputs: [velocity, rotation, body_rates, last_action, next_target]
  collect: {num_envs: 128}
# 9 DAgger rounds: with 6, every multi-case student dipped in round 4 (beta 0.06, its first round flown almost
# alone: e.g. Columns 94 -> 81 -> 95 -> 100 %) and the last three rounds moved 9-22 points (the notebook: git show 41dcc0e:docs/results.md)
distill: {rounds: 9}
eval: {runs_per_case: 20, cases: all}
