# A shipped policy (docs/assets.md): how it was trained, its checkpoint and what it flew.
kind: table1
world: racing
policy: student_pa
recipe: racing/student_pa
trained_by: pafl-vision recipe=racing/student_pa
commit: 1768b0a
was: assets/racing_student_pa_penalty
checkpoint: model_9.pt
sha256: 148f30a902b5bdb11912ae08a23ca23f289db071d1fa8dffbd88f6e4b4779470
evaluation:
  source: table.md
  runs_per_case: 20
  cases:
    0: {success: 1.0, time_s: 1.15}
    1: {success: 1.0, time_s: 1.08}
    2: {success: 1.0, time_s: 1.15}
    3: {success: 1.0, time_s: 1.13}
