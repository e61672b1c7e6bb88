# A drawn-world policy (docs/worlds.md, 'Drawn worlds'): how it was trained, its checkpoint and what it flew.
kind: generalise
world: rooms
policy: teacher_yaw_route
recipe: rooms/teacher_yaw_route
trained_by: pafl-train recipe=rooms/teacher_yaw_route
commit: 43a7619
was: runs/recipe/rooms/teacher_yaw_route/perceive
checkpoint: model_999.pt
sha256: 15df63aca807057dca266d258088a01f041f1084d3fbfd0e33d866645ee85d42
evaluation:
  source: docs/data/generalise.json (make generalise)
  split: test
  seeds: seeds 200000-200127
  layouts: 128
  flights: 256
  success_rate: 0.8008
  wilson_95:
  - 0.7476
  - 0.8451
  time_mean_s: 2.473
  time_over_pmm: 3.229
  validation:
    source: validation.json
    split: val
    iteration: 999
    success_rate: 0.76
    runs: 200
    layouts: 100
    case_time_over_pmm:
      '0': 3.3096950428289094
      '1': 3.2822561021214494
