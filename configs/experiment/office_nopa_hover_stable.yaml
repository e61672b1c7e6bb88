# @package _global_
# The Office k_pa = 0 teacher (assets/office_nopa, iteration 825: 89 / 91 % on cases 1 / 3 over 100 runs per case)
# trained on at its own settings with 100 validation flights per case and the stopping rule at 97 %, as
# office_teacher_hover_stable (named office_nopa_stable.yaml until office_nopa started its path starts moving; not a
# stage of pafl-table1 --train any more). Table I's Office k_pa = 0 row
# (assets/office_nopa_stable, iteration 1575: >= 98 % on every case over 100 runs) came from three runs of these
# settings one after another (400 iterations without the rule holding, then the rule at 95 % at 1475, then at 97 %
# at 1575: docs/results.md, "Office teachers trained on with 100 validation flights per case"); this file, their
# one-command form, was not run as such. The KL target and entropy bonus stay at the schedule's end, as in those runs.
defaults:
  - office_nopa
  - _self_
run_name: office_nopa_hover_stable
train:
  resume: assets/office_nopa/model_825.pt
  max_iterations: 1000
  validate_runs: 100
  anneal: {iterations: 400}
  stop_when: {success: 0.97}
curriculum: {speed: 0.0}  # as it was run: path starts at hover (office_teacher now starts them moving)
