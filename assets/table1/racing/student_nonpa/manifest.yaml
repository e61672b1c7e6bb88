# A shipped policy (docs/assets.md): how it was trained, its checkpoint and what it flew.
kind: table1
world: racing
policy: student_nonpa
recipe: racing/student_nonpa
trained_by: pafl-vision recipe=racing/student_nonpa
commit: a4b7d4c
was: assets/racing_student_nopa_restart
checkpoint: model_9.pt
sha256: a90a9e35bd1ee402c381e0effc3357018112b49281da7448298748089341541c
evaluation:
  source: table.md
  runs_per_case: 20
  cases:
    0: {success: 1.0, time_s: 1.16}
    1: {success: 1.0, time_s: 1.08}
    2: {success: 1.0, time_s: 1.16}
    3: {success: 1.0, time_s: 1.13}
