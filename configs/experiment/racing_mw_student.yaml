# @package _global_
# The vision student on Racing MW (Table III vision rows), distilled by DAgger from a Racing MW teacher:
# `pafl-vision experiment=racing_mw_student` (Table I's PA teacher) or
# `pafl-vision experiment=racing_mw_student student.teacher=<run>/model_<it>.pt` (e.g. the k_pa = 0 teacher;
# its run's eval.paper picks the paper's row). `make ablation` runs it after both teachers.
defaults:
  - columns_student
  - override /world: racing_mw
  - override /quad: planner
  - _self_
run_name: racing_mw_student
env: {case: 0}
student:
  teacher: assets/table1/racing_mw/teacher_pa/model_600.pt
  # one flight of the 80 m track is ~9 s (450 steps): every collection pass covers the whole track
  collect: {num_envs: 64, steps: 500}
# 10 DAgger rounds: the student first flies alone around round 4 (beta 0.06), and its own states only then
# dominate what each round adds; 6 rounds left its validation success swinging 80 -> 45 % (the notebook: git show 41dcc0e:docs/results.md)
distill: {steps_per_round: 500, rounds: 10}
eval: {runs_per_case: 50, cases: [0]}     # >= 50 runs per row (issue 9: Table III with intervals)
