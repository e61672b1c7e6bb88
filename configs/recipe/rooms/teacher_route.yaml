# Drawn Office-like rooms (world=drawn_rooms), PA teacher that perceives, whose guiding paths are planned around the
# layout's walls only (world.route_around=structure: the floor plan, doorway to doorway), so that it must see the
# furniture its path crosses, and its student can be told the same route (student input `route`,
# configs/recipe/rooms/student_route.yaml). As rooms/teacher_pa otherwise; the rule asks 3 validations in a row
# >= 88 %: a first run of this teacher peaked at 91.5 % and never held 90 % three times (docs/findings.md).
experiment: drawn_teacher
overrides: [world=drawn_rooms, world.route_around=structure, train.max_iterations=1000,
            "+algo.actor.distribution_cfg.std_range=[1.0e-3, 1.0]", "train.anneal={desired_kl: 0.002, entropy_coef: 0.0}"]
stages:
  - name: perceive
    stop_when: {success: 0.88, checkpoints: 3}
