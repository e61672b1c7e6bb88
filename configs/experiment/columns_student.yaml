# @package _global_
# The vision student on Columns case 0 (Table I, student column), distilled by DAgger from the shipped
# PA teacher (assets/columns_teacher/model_500.pt): `pafl-vision experiment=columns_student`.
# Teacher frames -> autoencoder -> DAgger -> teacher vs student over 20 runs; ~20 min on 2 CPU cores.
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
eval: {runs_per_case: 20, cases: [0]}
