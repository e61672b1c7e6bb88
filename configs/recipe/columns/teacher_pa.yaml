# Table I, Columns, PA teacher: one stage on every case with moving path starts and guiding paths chosen per case
# by their collision-free plan time (cases 2 and 3 planned with 1200 samples), until both bars are met.
experiment: columns_teacher
overrides: [seed=1, curriculum.speed=12.0, "path.per_case={2: {samples: 1200}, 3: {samples: 1200}}"]
stages:
  - name: paths
    stop_when: {success: 0.95, checkpoints: 5, time_over_pmm: 1.25}
