# Table I, Office, PA teacher: from scratch on the door routes to the success rule; then a minimum-time stage
# (no s(p), a cost per second of flight, r_pa as a penalty, the annealing restarted); then that stage twice more
# at twice the cost per second.
experiment: [office_teacher, _office_routes]
stages:
  - name: routes
    stop_when: {success: 0.95, checkpoints: 5}
  - name: fast
    overrides: [train.max_iterations=300, +train.anneal.restart=true, reward.terms.reached_distance.weight=0.0,
                +reward.terms.time.weight=-1.5, +reward.terms.perception_aware.params.baseline=1.0]
    stop_when: null
  - name: again
    overrides: [reward.terms.time.weight=-3.0]
    stop_when: null
    runs: 2
