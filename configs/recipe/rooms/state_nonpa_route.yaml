# Drawn Office-like rooms (world=drawn_rooms), k_pa = 0 teacher that perceives, on guiding paths planned around the
# walls only (world.route_around=structure): rooms/teacher_route with r_pa off, the k_pa = 0 side of the route
# students (configs/recipe/rooms/student_nonpa_route.yaml); the same rule, 3 validations in a row >= 88 %, which its
# first run never met: it levels off near 83 % and ends at train.max_iterations (85 % at iteration 999,
# docs/findings.md).
experiment: drawn_teacher
overrides: [world=drawn_rooms, world.route_around=structure, train.max_iterations=1000,
            "+algo.actor.distribution_cfg.std_range=[1.0e-3, 1.0]", "train.anneal={desired_kl: 0.002, entropy_coef: 0.0}",
            reward.terms.perception_aware.weight=0.0, eval.paper=state_nonpa]
stages:
  - name: perceive
    stop_when: {success: 0.88, checkpoints: 3}
