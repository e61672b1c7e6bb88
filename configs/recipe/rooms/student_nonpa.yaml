# Drawn rooms (world=drawn_rooms), k_pa = 0 vision student: the PA student's recipe distilled from the shipped k_pa = 0
# teacher (configs/recipe/rooms/state_nonpa.yaml); `pafl-vision recipe=rooms/student_nonpa`.
experiment: drawn_student
command: pafl-vision
overrides: [world=drawn_rooms, sensor.camera.mount_pitch_deg=15.0, student.teacher=assets/generalise/rooms/state_nonpa/model_350.pt]
stages:
  - name: distill
    stop_when: null
