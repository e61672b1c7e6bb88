# A drawn-world policy (docs/worlds.md, 'Drawn worlds'): how it was trained, its checkpoint and what it flew.
kind: generalise
world: rooms
policy: student_pa
recipe: rooms/student_pa
trained_by: pafl-vision recipe=rooms/student_pa
commit: af7f6f4
was: runs/data2x/rooms/student_pa/distill
checkpoint: model_9.pt
sha256: 053d0faf5b558bc6a883a5976ce7e28051b5f89e784df123afc1b85a75ba4cc9
evaluation:
  source: docs/data/generalise.json (make generalise)
  split: test
  seeds: seeds 200000-200127
  layouts: 128
  flights: 256
  success_rate: 0.668
  wilson_95:
  - 0.6082
  - 0.7228
  time_mean_s: 2.236
  time_over_pmm: 2.921
  validation:
    source: table.md
    split: val
    layouts: 100
    flights: 200
    success_rate: 0.685
