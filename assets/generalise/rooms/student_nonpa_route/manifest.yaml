# A drawn-world policy (docs/worlds.md, 'Drawn worlds'): how it was trained, its checkpoint and what it flew.
kind: generalise
world: rooms
policy: student_nonpa_route
recipe: rooms/student_nonpa_route
trained_by: pafl-vision recipe=rooms/student_nonpa_route
commit: 68c7412
was: runs/recipe/rooms/student_nonpa_route/distill
checkpoint: model_9.pt
sha256: b460d97d37903b7e5619e7d4319cd784d5feb979b912d78b706256d83dec5682
evaluation:
  source: docs/data/generalise.json (make generalise)
  split: test
  seeds: seeds 200000-200127
  layouts: 128
  flights: 256
  success_rate: 0.8672
  wilson_95:
  - 0.8201
  - 0.9034
  time_mean_s: 2.115
  time_over_pmm: 2.749
  validation:
    source: table.md
    split: val
    layouts: 100
    flights: 200
    success_rate: 0.83
