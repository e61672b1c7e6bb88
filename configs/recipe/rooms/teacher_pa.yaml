# Drawn Office-like rooms (world=drawn_rooms), PA teacher that perceives, with the action std capped at 1 and the
# annealed trust region from the start (the forest's first stage, without them, plateaued near 87 %): one stage, until 3 validations in a row fly
# >= 90 % on the validation layouts (the issue's bar for the second family; no time stage: the straight-line
# point-mass bound passes through the walls, so no time bar is set on it).
experiment: drawn_teacher
overrides: [world=drawn_rooms, train.max_iterations=1000, "+algo.actor.distribution_cfg.std_range=[1.0e-3, 1.0]",
            "train.anneal={desired_kl: 0.002, entropy_coef: 0.0}"]
stages:
  - name: perceive
    stop_when: {success: 0.9, checkpoints: 3}
