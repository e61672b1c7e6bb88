# A shipped policy (docs/assets.md): how it was trained, its checkpoint and what it flew.
kind: table1
world: racing
policy: teacher_pa
recipe: racing/teacher_pa
trained_by: pafl-train recipe=racing/teacher_pa
commit: 14315a6
was: assets/racing_teacher_pa_penalty
checkpoint: model_225.pt
sha256: f1323d771e9f8ce55f36b2aacab34d326796f9cd33f34d84d087af1d3a9fb50f
evaluation:
  source: eval_results_100runs.json
  runs_per_case: 100
  cases:
    0: {success: 1.0, time_s: 1.146}
    1: {success: 1.0, time_s: 1.076}
    2: {success: 1.0, time_s: 1.147}
    3: {success: 1.0, time_s: 1.137}
