# A drawn-world policy (docs/worlds.md, 'Drawn worlds'): how it was trained, its checkpoint and what it flew.
kind: generalise
world: rooms
policy: student_nonpa
recipe: rooms/student_nonpa
trained_by: pafl-vision recipe=rooms/student_nonpa
commit: af7f6f4
was: runs/data2x/rooms/student_nonpa/distill
checkpoint: model_9.pt
sha256: f20592fdbe00b61eb39af7e0230c344d4e84a139f7cb7befa7501c53207c6188
evaluation:
  source: docs/data/generalise.json (make generalise)
  split: test
  seeds: seeds 200000-200127
  layouts: 128
  flights: 256
  success_rate: 0.6836
  wilson_95:
  - 0.6243
  - 0.7375
  time_mean_s: 2.12
  time_over_pmm: 2.756
  validation:
    source: table.md
    split: val
    layouts: 100
    flights: 200
    success_rate: 0.68
