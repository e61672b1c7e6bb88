# A shipped policy (docs/assets.md): how it was trained, its checkpoint and what it flew.
kind: table1
world: racing_mw
policy: student_nonpa
recipe: racing_mw/student_nonpa
trained_by: pafl-vision recipe=racing_mw/student_nonpa
commit: f9d3fb6
was: assets/racing_mw_student_nopa_miss
checkpoint: model_10.pt
sha256: 1fa6028d2b0f985c94c053193bf03f019669290b09a9109c7381ebe476a05215
evaluation:
  source: table.md
  runs_per_case: 50
  cases:
    0: {success: 1.0, time_s: 7.31}
