# A drawn-world policy (docs/worlds.md, 'Drawn worlds'): how it was trained, its checkpoint and what it flew.
kind: generalise
world: rooms
policy: teacher_route
recipe: rooms/teacher_route
trained_by: pafl-train recipe=rooms/teacher_route
commit: 8dd0103
was: runs/recipe/rooms/teacher_route/perceive
checkpoint: model_700.pt
sha256: 1c7007758426f1418fb34b29893054441ffe809604383037f822a119caac38c0
evaluation:
  source: docs/data/generalise.json (make generalise)
  split: test
  seeds: seeds 200000-200127
  layouts: 128
  flights: 256
  success_rate: 0.9375
  wilson_95:
  - 0.9009
  - 0.9612
  time_mean_s: 2.161
  time_over_pmm: 2.804
  validation:
    source: validation.json
    split: val
    iteration: 700
    success_rate: 0.915
    runs: 200
    layouts: 100
    case_time_over_pmm:
      '0': 2.8450684207348855
      '1': 2.786485285163896
