# A drawn-world policy (docs/worlds.md, 'Drawn worlds'): how it was trained, its checkpoint and what it flew.
kind: generalise
world: rooms
policy: student_yaw_route
recipe: rooms/student_yaw_route
trained_by: pafl-vision recipe=rooms/student_yaw_route
commit: 43a7619
was: runs/recipe/rooms/student_yaw_route/distill
checkpoint: model_9.pt
sha256: 9214a159a47d253490b4d50a180bf7ff60668b272537e15bad6a626f0f879b7b
evaluation:
  source: docs/data/generalise.json (make generalise)
  split: test
  seeds: seeds 200000-200127
  layouts: 128
  flights: 256
  success_rate: 0.7773
  wilson_95:
  - 0.7225
  - 0.824
  time_mean_s: 2.416
  time_over_pmm: 3.16
  validation:
    source: table.md
    split: val
    layouts: 100
    flights: 200
    success_rate: 0.745
