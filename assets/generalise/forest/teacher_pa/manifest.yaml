# A drawn-world policy (docs/worlds.md, 'Drawn worlds'): how it was trained, its checkpoint and what it flew.
kind: generalise
world: forest
policy: teacher_pa
recipe: forest/teacher_pa
trained_by: pafl-train recipe=forest/teacher_pa
commit: d105369
was: runs/recipe/forest/teacher_pa/polish
checkpoint: model_1084.pt
sha256: 23ce7cc54617d2cf531c6fb03b2930697af35c102c2fab2c15da7a7e57447dd0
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
  time_mean_s: 1.46
  time_over_pmm: 1.541
  validation:
    source: validation.json
    split: val
    iteration: 1084
    success_rate: 0.93
    runs: 200
    layouts: 100
    case_time_over_pmm:
      '0': 1.5587314585142769
      '1': 1.5887735855489344
