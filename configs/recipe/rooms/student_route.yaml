# Drawn rooms (world=drawn_rooms), PA vision student told the floor plan: DAgger from the PA teacher whose guiding
# paths keep clear of the walls only (configs/recipe/rooms/teacher_route.yaml), with the route beside today's inputs
# (student input `route`: γ(t), the path point, the tangent and the progress of that walls-only path, which a
# building's plan gives; never the furniture it crosses). Otherwise rooms/student_pa;
# `pafl-vision recipe=rooms/student_route`, then pafl-generalise on the test layouts.
experiment: drawn_student
command: pafl-vision
overrides: [world=drawn_rooms, world.route_around=structure, sensor.camera.mount_pitch_deg=15.0,
            student.teacher=assets/generalise/rooms/teacher_route/model_700.pt,
            "student.inputs=[velocity,rotation,body_rates,last_action,next_target,route]"]
stages:
  - name: distill
    stop_when: null
