# A shipped policy (docs/assets.md): how it was trained, its checkpoint and what it flew.
kind: table1
world: racing_mw
policy: teacher_pa
recipe: racing_mw/teacher_pa
trained_by: pafl-train recipe=racing_mw/teacher_pa
commit: 5c5bd25
was: assets/racing_mw_teacher_focus/fast
checkpoint: model_600.pt
sha256: 225939b53f9f4023c45b737ab16376641b4f6978010d055f6c6d19e0bbc5e1ff
evaluation:
  source: eval_results_100runs.json
  runs_per_case: 100
  cases:
    0: {success: 1.0, time_s: 7.348}
