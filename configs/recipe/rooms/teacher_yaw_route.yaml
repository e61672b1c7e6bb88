# Drawn Office-like rooms (world=drawn_rooms), the hard-wired yaw baseline on guiding paths planned around the walls
# only (world.route_around=structure): rooms/state_nonpa_route with the yaw rate set to point the camera along the
# direction of flight (env.action=yaw_to_velocity) instead of learnt from r_pa; the same rule as the route teachers,
# 3 validations in a row >= 88 %, which its first run never met: it levels off near 78 % and ends at
# train.max_iterations (76 % at iteration 999, 59 min beside distillations); its student:
# configs/recipe/rooms/student_yaw_route.yaml.
experiment: drawn_teacher
overrides: [world=drawn_rooms, world.route_around=structure, train.max_iterations=1000,
            "+algo.actor.distribution_cfg.std_range=[1.0e-3, 1.0]", "train.anneal={desired_kl: 0.002, entropy_coef: 0.0}",
            reward.terms.perception_aware.weight=0.0, eval.paper=state_nonpa, env.action.name=yaw_to_velocity]
stages:
  - name: perceive
    stop_when: {success: 0.88, checkpoints: 3}
