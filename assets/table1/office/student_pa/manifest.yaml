# A shipped policy (docs/assets.md): how it was trained, its checkpoint and what it flew.
kind: table1
world: office
policy: student_pa
recipe: office/student_pa
trained_by: pafl-vision recipe=office/student_pa
commit: fa47c19
was: assets/office_student_routes
checkpoint: model_9.pt
sha256: c6712900f0fa891612d26c93818fb50c44befea636ea05f85089c15dca9ef510
evaluation:
  source: table.md
  runs_per_case: 20
  cases:
    0: {success: 1.0, time_s: 1.56}
    1: {success: 1.0, time_s: 2.31}
    2: {success: 1.0, time_s: 1.29}
    3: {success: 1.0, time_s: 1.6}
