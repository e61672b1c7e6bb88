# A shipped policy (docs/assets.md): how it was trained, its checkpoint and what it flew.
kind: table1
world: racing
policy: state_nonpa
recipe: racing/state_nonpa
trained_by: pafl-train recipe=racing/state_nonpa
commit: ac7fd0a
was: assets/racing_nopa_restart
checkpoint: model_449.pt
sha256: 0388e010b3bb799cd88a7812e865fdbeb7658bef3a5e79fecdd593529027984d
evaluation:
  source: eval_results_100runs.json
  runs_per_case: 100
  cases:
    0: {success: 1.0, time_s: 1.162}
    1: {success: 1.0, time_s: 1.078}
    2: {success: 1.0, time_s: 1.158}
    3: {success: 1.0, time_s: 1.136}
