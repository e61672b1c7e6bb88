# A shipped policy (docs/assets.md): how it was trained, its checkpoint and what it flew.
kind: table1
world: columns
policy: student_nonpa
recipe: columns/student_nonpa
trained_by: pafl-vision recipe=columns/student_nonpa
commit: 3cf7573
was: assets/columns_student_nopa_paths_s1
checkpoint: model_9.pt
sha256: 48586cdb4bc814a43273056571c3732e257584967cf18dd5a1cfc2d287800557
evaluation:
  source: table.md
  runs_per_case: 20
  cases:
    0: {success: 1.0, time_s: 1.12}
    1: {success: 1.0, time_s: 1.09}
    2: {success: 1.0, time_s: 1.1}
    3: {success: 1.0, time_s: 1.35}
