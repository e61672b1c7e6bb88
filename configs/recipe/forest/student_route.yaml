# Drawn forests (world=drawn_forest), PA vision student of the straight-line teacher
# (configs/recipe/forest/teacher_route.yaml): DAgger over the training layouts with the route beside today's inputs
# (student input `route`: γ(t), the path point, the tangent and the progress of the straight start-goal line, which
# its goal alone gives; never a column). The camera as the rooms students' (86 deg wide, tilted up 15 deg);
# `pafl-vision recipe=forest/student_route`, then pafl-generalise on the test layouts.
experiment: drawn_student
command: pafl-vision
overrides: [world=drawn_forest, world.route_around=structure, sensor.camera.mount_pitch_deg=15.0,
            student.teacher=assets/generalise/forest/teacher_route/model_500.pt,
            "student.inputs=[velocity,rotation,body_rates,last_action,next_target,route]"]
stages:
  - name: distill
    stop_when: null
