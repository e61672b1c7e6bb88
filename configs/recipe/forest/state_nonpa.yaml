# Drawn forests (world=drawn_forest), k_pa = 0 teacher that perceives (the PA recipe with r_pa off): first until 3
# validations in a row fly >= 85 % on the validation layouts, then a minimum-time stage (no s(p), a cost per second of flight, r_pa as a penalty, the
# annealing restarted) until 5 validations in a row fly >= 95 % with the newest at <= 1.3 x each flight's point-mass
# bound.
experiment: drawn_teacher
overrides: [reward.terms.perception_aware.weight=0.0, eval.paper=state_nonpa]
stages:
  - name: perceive
    stop_when: {success: 0.85, checkpoints: 3}
  - name: fast
    overrides: [algo.save_interval=25, train.max_iterations=287, "+algo.actor.distribution_cfg.std_range=[1.0e-3, 1.0]",
                reward.terms.reached_distance.weight=0.0, +reward.terms.time.weight=-1.5,
                +reward.terms.perception_aware.params.baseline=1.0,
                "train.anneal={desired_kl: 0.002, entropy_coef: 0.0, restart: true, iterations: 800}"]
    stop_when: {success: 0.95, checkpoints: 5, time_over_pmm: 1.3}
