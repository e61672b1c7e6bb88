# Table I, Racing, k_pa = 0 state teacher: from scratch to the success rule, then a minimum-time stage (no s(p),
# a cost per second of flight, the annealing restarted) of 250 iterations.
experiment: racing_teacher
overrides: [reward.terms.perception_aware.weight=0.0, eval.paper=state_nonpa]
stages:
  - name: nopa
    stop_when: {success: 0.95, checkpoints: 5}
  - name: fast
    overrides: [train.max_iterations=250, +train.anneal.restart=true, reward.terms.reached_distance.weight=0.0,
                +reward.terms.time.weight=-1.5]
    stop_when: null
