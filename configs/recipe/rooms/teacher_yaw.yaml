# Drawn Office-like rooms (world=drawn_rooms), the hard-wired yaw baseline: the k_pa = 0 teacher's recipe with the
# yaw rate about the vertical set to point the camera along the direction of flight (env.action=yaw_to_velocity,
# pafl.env.actions) instead of learnt from r_pa; its student: configs/recipe/rooms/student_yaw.yaml.
experiment: drawn_teacher
overrides: [world=drawn_rooms, train.max_iterations=1000, "+algo.actor.distribution_cfg.std_range=[1.0e-3, 1.0]",
            "train.anneal={desired_kl: 0.002, entropy_coef: 0.0}", reward.terms.perception_aware.weight=0.0,
            eval.paper=state_nonpa, env.action.name=yaw_to_velocity]
stages:
  - name: perceive
    stop_when: {success: 0.9, checkpoints: 3}
