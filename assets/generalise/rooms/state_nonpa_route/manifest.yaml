# A drawn-world policy (docs/worlds.md, 'Drawn worlds'): how it was trained, its checkpoint and what it flew.
kind: generalise
world: rooms
policy: state_nonpa_route
recipe: rooms/state_nonpa_route
trained_by: pafl-train recipe=rooms/state_nonpa_route
commit: 0c56367
was: runs/recipe/rooms/state_nonpa_route/perceive
checkpoint: model_999.pt
sha256: d650ab95cc7e0cae1f2d35b6ad275656ca89456e1cc3b0d9482c52978df84851
evaluation:
  source: docs/data/generalise.json (make generalise)
  split: test
  seeds: seeds 200000-200127
  layouts: 128
  flights: 256
  success_rate: 0.8438
  wilson_95:
  - 0.7942
  - 0.8831
  time_mean_s: 2.086
  time_over_pmm: 2.719
  validation:
    source: validation.json
    split: val
    iteration: 999
    success_rate: 0.85
    runs: 200
    layouts: 100
    case_time_over_pmm:
      '0': 2.957132967241499
      '1': 2.7868459074986998
