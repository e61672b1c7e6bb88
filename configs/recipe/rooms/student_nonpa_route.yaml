# Drawn rooms (world=drawn_rooms), k_pa = 0 vision student told the floor plan: rooms/student_route's settings
# distilled from the k_pa = 0 teacher on the walls-only paths (configs/recipe/rooms/state_nonpa_route.yaml), the
# k_pa = 0 side of Table III for the route students; `pafl-vision recipe=rooms/student_nonpa_route`.
experiment: drawn_student
command: pafl-vision
overrides: [world=drawn_rooms, world.route_around=structure, sensor.camera.mount_pitch_deg=15.0,
            student.teacher=assets/generalise/rooms/state_nonpa_route/model_999.pt,
            "student.inputs=[velocity,rotation,body_rates,last_action,next_target,route]"]
stages:
  - name: distill
    stop_when: null
