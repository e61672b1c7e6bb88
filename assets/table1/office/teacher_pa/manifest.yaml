# A shipped policy (docs/assets.md): how it was trained, its checkpoint and what it flew.
kind: table1
world: office
policy: teacher_pa
recipe: office/teacher_pa
trained_by: pafl-train recipe=office/teacher_pa
commit: f43b3cb
was: assets/office_teacher_routes
checkpoint: model_1447.pt
sha256: 48cb9d4d3faa87bff0058d3ab29e41266cca8eb2b939975795a9bcc3631268bc
evaluation:
  source: eval_results_100runs.json
  runs_per_case: 100
  cases:
    0: {success: 1.0, time_s: 1.568}
    1: {success: 1.0, time_s: 2.275}
    2: {success: 1.0, time_s: 1.293}
    3: {success: 1.0, time_s: 1.602}
