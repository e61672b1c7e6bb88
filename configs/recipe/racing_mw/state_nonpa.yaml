# Table I, Racing MW, k_pa = 0 state teacher: from scratch with r_pa off and a missed gate priced as a crash,
# stopped at the first validated checkpoint at the success bar (651 iterations: also the annealing horizon);
# then the minimum-time stage (no s(p), twice the cost per second of flight) until both bars are met, 150
# iterations at most; then that stage once more, 400 at most.
experiment: [racing_mw_teacher, _stable_updates]
overrides: [seed=1, curriculum.speed=15.0, curriculum.focus=0.5, reward.terms.perception_aware.weight=0.0,
            eval.paper=state_nonpa, +reward.terms.missed_waypoint.weight=-5.0]
stages:
  - name: miss
    overrides: [train.max_iterations=651]
    stop_when: {success: 0.95, checkpoints: 1}
  - name: fast
    overrides: [train.max_iterations=150, +train.anneal.restart=true, reward.terms.reached_distance.weight=0.0,
                +reward.terms.time.weight=-3.0, +reward.terms.perception_aware.params.baseline=1.0]
    stop_when: {success: 0.95, checkpoints: 5, time_over_pmm: 1.25}
  - name: again
    overrides: [train.max_iterations=400]
    stop_when: {success: 0.95, checkpoints: 5, time_over_pmm: 1.25}
