# A shipped policy (docs/assets.md): how it was trained, its checkpoint and what it flew.
kind: table1
world: columns
policy: student_pa
recipe: columns/student_pa
trained_by: pafl-vision recipe=columns/student_pa
commit: 3cf7573
was: assets/columns_student_paths_s1
checkpoint: model_9.pt
sha256: 16d9afb3dac30dc035a76d8468fa3b980e41ffed523353d0be01cd0710fe797d
evaluation:
  source: table.md
  runs_per_case: 20
  cases:
    0: {success: 1.0, time_s: 1.12}
    1: {success: 1.0, time_s: 1.1}
    2: {success: 1.0, time_s: 1.12}
    3: {success: 1.0, time_s: 1.33}
