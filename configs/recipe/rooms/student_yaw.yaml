# Drawn rooms (world=drawn_rooms), the hard-wired yaw baseline's vision student: the PA student's recipe distilled from
# the shipped hard-wired yaw teacher (configs/recipe/rooms/teacher_yaw.yaml); it flies through the teacher's action
# layer (env.action=yaw_to_velocity, taken from the teacher's run); `pafl-vision recipe=rooms/student_yaw`.
experiment: drawn_student
command: pafl-vision
overrides: [world=drawn_rooms, sensor.camera.mount_pitch_deg=15.0, student.teacher=assets/generalise/rooms/teacher_yaw/model_800.pt]
stages:
  - name: distill
    stop_when: null
