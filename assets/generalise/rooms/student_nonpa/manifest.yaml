# A drawn-world policy (docs/worlds.md, 'Drawn worlds'): how it was trained, its checkpoint and what it flew.
kind: generalise
world: rooms
policy: student_nonpa
recipe: rooms/student_nonpa
trained_by: pafl-vision recipe=rooms/student_nonpa
commit: 762166c
was: runs/ablation/seeds_rooms/rooms/state_nonpa_s0
checkpoint: model_9.pt
sha256: 39ef5a58241706aab77a20be07007a2a23e39f8169c9a9aab96f34e278288ebe
evaluation:
  source: docs/data/generalise.json (make generalise)
  split: test
  seeds: seeds 200000-200127
  layouts: 128
  flights: 256
  success_rate: 0.5977
  wilson_95:
  - 0.5366
  - 0.6559
  time_mean_s: 2.218
  time_over_pmm: 2.891
  validation:
    source: table.md
    split: val
    layouts: 100
    flights: 200
    success_rate: 0.67
