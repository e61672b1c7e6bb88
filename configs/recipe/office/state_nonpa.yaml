# Table I, Office, k_pa = 0 state teacher: the PA teacher's recipe with r_pa off (so without its penalty form).
experiment: [office_teacher, _office_routes]
overrides: [reward.terms.perception_aware.weight=0.0, eval.paper=state_nonpa]
stages:
  - name: routes
    stop_when: {success: 0.95, checkpoints: 5}
  - name: fast
    overrides: [train.max_iterations=300, +train.anneal.restart=true, reward.terms.reached_distance.weight=0.0,
                +reward.terms.time.weight=-1.5]
    stop_when: null
  - name: again
    overrides: [reward.terms.time.weight=-3.0]
    stop_when: null
    runs: 2
