# A shipped policy (docs/assets.md): how it was trained, its checkpoint and what it flew.
kind: table1
world: columns
policy: teacher_pa
recipe: columns/teacher_pa
trained_by: pafl-train recipe=columns/teacher_pa
commit: 4c1b8f8
was: assets/seeds/columns_teacher_paths_s1
checkpoint: model_175.pt
sha256: 81f634a26f2727897acdd2e06614bafb34a941ea600c4a3c1496f383c1a5195b
evaluation:
  source: eval_results_100runs.json
  runs_per_case: 100
  cases:
    0: {success: 1.0, time_s: 1.114}
    1: {success: 1.0, time_s: 1.109}
    2: {success: 1.0, time_s: 1.115}
    3: {success: 1.0, time_s: 1.327}
