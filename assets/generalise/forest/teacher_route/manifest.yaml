# A drawn-world policy (docs/worlds.md, 'Drawn worlds'): how it was trained, its checkpoint and what it flew.
kind: generalise
world: forest
policy: teacher_route
recipe: forest/teacher_route
trained_by: pafl-train recipe=forest/teacher_route
commit: 39e4f87
was: runs/recipe/forest/teacher_route/perceive
checkpoint: model_500.pt
sha256: b5ff33f0dda2e3315b6ec898f0f9caa4ec1ae144c9b2e1a526bb9cca532419d6
evaluation:
  source: docs/data/generalise.json (make generalise)
  split: test
  seeds: seeds 200000-200127
  layouts: 128
  flights: 256
  success_rate: 0.8828
  wilson_95:
  - 0.8376
  - 0.9167
  time_mean_s: 2.363
  time_over_pmm: 2.49
  validation:
    source: validation.json
    split: val
    iteration: 500
    success_rate: 0.86
    runs: 200
    layouts: 100
    case_time_over_pmm:
      '0': 2.4974412174563057
      '1': 2.4939322176199537
