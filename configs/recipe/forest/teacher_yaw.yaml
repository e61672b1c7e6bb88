# Drawn forests (world=drawn_forest), the hard-wired yaw baseline: the k_pa = 0 teacher's recipe (its stages
# unchanged), then a stage with the yaw rate about the vertical set to point the camera along the direction of
# flight (env.action=yaw_to_velocity, pafl.env.actions) until 3 validations in a row fly >= 85 %, then the smooth
# stage of the PA and k_pa = 0 recipes (action_rate -0.2, 200 iterations); its student:
# configs/recipe/forest/student_yaw.yaml.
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
  - name: yaw
    overrides: [env.action.name=yaw_to_velocity, train.max_iterations=300, train.anneal.restart=false]
    stop_when: {success: 0.85, checkpoints: 3}
  - name: smooth
    overrides: [+reward.terms.action_rate.weight=-0.2, train.max_iterations=200, train.anneal.restart=true,
                train.anneal.iterations=200]
    stop_when: null
