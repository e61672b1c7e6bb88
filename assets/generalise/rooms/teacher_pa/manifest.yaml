# A drawn-world policy (docs/worlds.md, 'Drawn worlds'): how it was trained, its checkpoint and what it flew.
kind: generalise
world: rooms
policy: teacher_pa
recipe: rooms/teacher_pa
trained_by: pafl-train recipe=rooms/teacher_pa
commit: 7054297
was: runs/recipe/rooms/teacher_pa/perceive
checkpoint: model_250.pt
sha256: 941fd0daf68faf78ef34a36c3911c7d918f1dae8d7e8f7cbbe565b5d38c60318
evaluation:
  source: docs/data/generalise.json (make generalise)
  split: test
  seeds: seeds 200000-200127
  layouts: 128
  flights: 256
  success_rate: 0.957
  wilson_95:
  - 0.9247
  - 0.9758
  time_mean_s: 1.966
  time_over_pmm: 2.556
  validation:
    source: validation.json
    split: val
    iteration: 250
    success_rate: 0.94
    runs: 200
    layouts: 100
    case_time_over_pmm:
      '0': 2.600226338418824
      '1': 2.5775376096822935
