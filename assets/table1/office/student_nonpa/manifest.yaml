# A shipped policy (docs/assets.md): how it was trained, its checkpoint and what it flew.
kind: table1
world: office
policy: student_nonpa
recipe: office/student_nonpa
trained_by: pafl-vision recipe=office/student_nonpa
commit: 325a5ea
was: assets/office_student_nopa_routes
checkpoint: model_9.pt
sha256: c6cc7312ebf8990c9398575207b0b0c54e678b8f41015f86365b997457f1b880
evaluation:
  source: table.md
  runs_per_case: 20
  cases:
    0: {success: 1.0, time_s: 1.53}
    1: {success: 1.0, time_s: 2.17}
    2: {success: 1.0, time_s: 1.28}
    3: {success: 1.0, time_s: 1.57}
