# Drawn rooms (world=drawn_rooms), the hard-wired yaw baseline's vision student told the floor plan: rooms/student_route's
# settings distilled from the hard-wired yaw teacher on the walls-only paths (configs/recipe/rooms/teacher_yaw_route.yaml),
# flying through its action layer (env.action=yaw_to_velocity, taken from the teacher's run);
# `pafl-vision recipe=rooms/student_yaw_route`.
experiment: drawn_student
command: pafl-vision
overrides: [world=drawn_rooms, world.route_around=structure, sensor.camera.mount_pitch_deg=15.0,
            student.teacher=assets/generalise/rooms/teacher_yaw_route/model_999.pt,
            "student.inputs=[velocity,rotation,body_rates,last_action,next_target,route]"]
stages:
  - name: distill
    stop_when: null
