# A shipped policy (docs/assets.md): how it was trained, its checkpoint and what it flew.
kind: table1
world: columns
policy: state_nonpa
recipe: columns/state_nonpa
trained_by: pafl-train recipe=columns/state_nonpa
commit: ca18fe9
was: assets/seeds/columns_nopa_paths_s1
checkpoint: model_175.pt
sha256: 1428c2dd86a6c8c0d9d837c7ead213731e8636054e1ce9f8be008760fed865cd
evaluation:
  source: eval_results_100runs.json
  runs_per_case: 100
  cases:
    0: {success: 1.0, time_s: 1.124}
    1: {success: 1.0, time_s: 1.093}
    2: {success: 1.0, time_s: 1.1}
    3: {success: 1.0, time_s: 1.348}
