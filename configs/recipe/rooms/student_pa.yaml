# Drawn rooms (world=drawn_rooms), PA vision student: DAgger from the shipped PA teacher that perceives
# (configs/recipe/rooms/teacher_pa.yaml) over the training layouts, validated on the validation layouts after every
# round (the best round kept); the camera tilted up 15 deg (the rooms teacher flies a median 18 deg nose-down); `pafl-vision recipe=rooms/student_pa`, then pafl-generalise on the test layouts.
experiment: drawn_student
command: pafl-vision
overrides: [world=drawn_rooms, sensor.camera.mount_pitch_deg=15.0, student.teacher=assets/generalise/rooms/teacher_pa/model_250.pt]
stages:
  - name: distill
    stop_when: null
