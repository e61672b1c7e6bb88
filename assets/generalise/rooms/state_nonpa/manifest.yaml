# A drawn-world policy (docs/worlds.md, 'Drawn worlds'): how it was trained, its checkpoint and what it flew.
kind: generalise
world: rooms
policy: state_nonpa
recipe: rooms/state_nonpa
trained_by: pafl-train recipe=rooms/state_nonpa
commit: 7054297
was: runs/recipe/rooms/state_nonpa/perceive
checkpoint: model_350.pt
sha256: ad097319227753400993f3bbb9f2d77fc9fbd096fdb07886ad993366ee83fbc4
evaluation:
  source: docs/data/generalise.json (make generalise)
  split: test
  seeds: seeds 200000-200127
  layouts: 128
  flights: 256
  success_rate: 0.9492
  wilson_95:
  - 0.9151
  - 0.9701
  time_mean_s: 1.84
  time_over_pmm: 2.392
  validation:
    source: validation.json
    split: val
    iteration: 350
    success_rate: 0.93
    runs: 200
    layouts: 100
    case_time_over_pmm:
      '0': 2.427602903309091
      '1': 2.375652118841423
