# A shipped policy (docs/assets.md): how it was trained, its checkpoint and what it flew.
kind: table1
world: racing_mw
policy: student_pa
recipe: racing_mw/student_pa
trained_by: pafl-vision recipe=racing_mw/student_pa
commit: fb623fc
was: assets/racing_mw_student_focus
checkpoint: model_10.pt
sha256: 8703b9e0847ba69785114eae91f5b73582c91818d568c002b1a2567e00281dd3
evaluation:
  source: table.md
  runs_per_case: 50
  cases:
    0: {success: 1.0, time_s: 7.37}
