# A drawn-world policy (docs/worlds.md, 'Drawn worlds'): how it was trained, its checkpoint and what it flew.
kind: generalise
world: rooms
policy: teacher_yaw
recipe: rooms/teacher_yaw
trained_by: pafl-train recipe=rooms/teacher_yaw
commit: 9425eaf
was: runs/recipe/rooms/teacher_yaw/perceive
checkpoint: model_800.pt
sha256: 976d9bda270962f486dd53334c87cb30fe8e663b0b417434c74d9c1246c9d694
evaluation:
  source: docs/data/generalise.json (make generalise)
  split: test
  seeds: seeds 200000-200127
  layouts: 128
  flights: 256
  success_rate: 0.9141
  wilson_95:
  - 0.8733
  - 0.9426
  time_mean_s: 1.868
  time_over_pmm: 2.43
  validation:
    source: validation.json
    split: val
    iteration: 800
    success_rate: 0.92
    runs: 200
    layouts: 100
    case_time_over_pmm:
      '0': 2.525085005880999
      '1': 2.4235782993530113
