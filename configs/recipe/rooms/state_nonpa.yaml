# Drawn Office-like rooms (world=drawn_rooms), k_pa = 0 teacher that perceives: the PA recipe with r_pa off.
experiment: drawn_teacher
overrides: [world=drawn_rooms, train.max_iterations=1000, "+algo.actor.distribution_cfg.std_range=[1.0e-3, 1.0]",
            "train.anneal={desired_kl: 0.002, entropy_coef: 0.0}", reward.terms.perception_aware.weight=0.0, eval.paper=state_nonpa]
stages:
  - name: perceive
    stop_when: {success: 0.9, checkpoints: 3}
