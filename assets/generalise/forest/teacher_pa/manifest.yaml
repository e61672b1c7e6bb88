# A drawn-world policy (docs/worlds.md, 'Drawn worlds'): how it was trained, its checkpoint and what it flew.
kind: generalise
world: forest
policy: teacher_pa
recipe: forest/teacher_pa
trained_by: pafl-train recipe=forest/teacher_pa
commit: 7054297
was: runs/recipe/forest/teacher_pa/fast
checkpoint: model_685.pt
sha256: e20e2a9c2c759a1e543dd35a0926439bca961b7c8bde4ac224d722b5e663421a
evaluation:
  source: docs/data/generalise.json (make generalise)
  split: test
  seeds: seeds 200000-200127
  layouts: 128
  flights: 256
  success_rate: 0.8281
  wilson_95:
  - 0.7771
  - 0.8694
  time_mean_s: 1.453
  time_over_pmm: 1.536
  validation:
    source: validation.json
    split: val
