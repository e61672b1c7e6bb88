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
  source: validation.json
  split: val
  iteration: 1084
  success_rate: 0.93
  runs: 200
  layouts: 100
  case_time_over_pmm:
    '0': 1.5587314585142769
    '1': 1.5887735855489344
