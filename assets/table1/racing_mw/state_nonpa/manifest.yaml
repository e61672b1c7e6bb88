# A shipped policy (docs/assets.md): how it was trained, its checkpoint and what it flew.
kind: table1
world: racing_mw
policy: state_nonpa
recipe: racing_mw/state_nonpa
trained_by: pafl-train recipe=racing_mw/state_nonpa
commit: 303e067
was: assets/seeds/racing_mw_nopa_miss_s1/short
checkpoint: model_775.pt
sha256: f26f0a9161e47135ed2b4cdcdccf4a3ff8b1bd249d202f130326d2c6692f1022
evaluation:
  source: eval_results_100runs.json
  runs_per_case: 100
  cases:
    0: {success: 1.0, time_s: 7.325}
