# A shipped policy (docs/assets.md): how it was trained, its checkpoint and what it flew.
kind: table1
world: office
policy: state_nonpa
recipe: office/state_nonpa
trained_by: pafl-train recipe=office/state_nonpa
commit: '9604218'
was: assets/office_nopa_routes
checkpoint: model_1197.pt
sha256: 71b7f53ab4db21bbbd3a9812134ef08c17fa8588bb4835610040d8532a52281b
evaluation:
  source: eval_results_100runs.json
  runs_per_case: 100
  cases:
    0: {success: 1.0, time_s: 1.53}
    1: {success: 1.0, time_s: 2.17}
    2: {success: 1.0, time_s: 1.282}
    3: {success: 1.0, time_s: 1.574}
