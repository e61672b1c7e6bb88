# A drawn-world policy (docs/worlds.md, 'Drawn worlds'): how it was trained, its checkpoint and what it flew.
kind: generalise
world: rooms
policy: student_route
recipe: rooms/student_route
trained_by: pafl-vision recipe=rooms/student_route
commit: 29e8e41
was: runs/recipe/rooms/student_route/distill
checkpoint: model_9.pt
sha256: cdba99883104a00dbb777bfd1fd3bd3e440ad08a263bbbdfd1e3e2f2a9214c84
evaluation:
  source: docs/data/generalise.json (make generalise)
  split: test
  seeds: seeds 200000-200127
  layouts: 128
  flights: 256
  success_rate: 0.8984
  wilson_95:
  - 0.8553
  - 0.9297
  time_mean_s: 2.085
  time_over_pmm: 2.709
  validation:
    source: table.md
    split: val
    layouts: 100
    flights: 200
    success_rate: 0.875
