# Table I, Columns, k_pa = 0 state teacher: the PA teacher's recipe with r_pa off.
experiment: columns_teacher
overrides: [seed=1, curriculum.speed=12.0, "path.per_case={2: {samples: 1200}, 3: {samples: 1200}}",
            reward.terms.perception_aware.weight=0.0, eval.paper=state_nonpa]
stages:
  - name: paths
    stop_when: {success: 0.95, checkpoints: 5, time_over_pmm: 1.25}
