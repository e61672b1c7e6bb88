# Table I, Racing MW, PA teacher: from scratch with moving, focused path starts to the success rule; then a
# minimum-time stage (no s(p), a cost per second of flight, r_pa as a penalty, the annealing restarted) until
# both bars are met, 300 iterations at most.
experiment: [racing_mw_teacher, _stable_updates]
overrides: [curriculum.speed=15.0, curriculum.focus=0.5]
stages:
  - name: focus
    overrides: [train.max_iterations=1400]
    stop_when: {success: 0.95, checkpoints: 5}
  - name: fast
    overrides: [train.max_iterations=300, +train.anneal.restart=true, reward.terms.reached_distance.weight=0.0,
                +reward.terms.time.weight=-1.5, +reward.terms.perception_aware.params.baseline=1.0]
    stop_when: {success: 0.95, checkpoints: 5, time_over_pmm: 1.25}
