# Drawn forests (world=drawn_forest), PA teacher that perceives: first until 3 validations in a row fly >= 85 % on the validation layouts, then a
# minimum-time stage (no s(p), a cost per second of flight, r_pa as a penalty, the annealing restarted) until 5
# validations in a row fly >= 95 % with the newest at <= 1.3 x each flight's point-mass bound, then the same stage
# for 400 more iterations, its annealing going on where it stood (polish).
experiment: drawn_teacher
stages:
  - name: perceive
    stop_when: {success: 0.85, checkpoints: 3}
  - name: fast
    overrides: [algo.save_interval=25, train.max_iterations=285, "+algo.actor.distribution_cfg.std_range=[1.0e-3, 1.0]",
                reward.terms.reached_distance.weight=0.0, +reward.terms.time.weight=-1.5,
                +reward.terms.perception_aware.params.baseline=1.0,
                "train.anneal={desired_kl: 0.002, entropy_coef: 0.0, restart: true, iterations: 800}"]
    stop_when: {success: 0.95, checkpoints: 5, time_over_pmm: 1.3}
  - name: polish
    overrides: [train.max_iterations=400, train.anneal.restart=false]
    stop_when: {success: 0.95, checkpoints: 5, time_over_pmm: 1.3}
