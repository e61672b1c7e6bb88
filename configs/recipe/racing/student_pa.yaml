# Table I, racing, the PA vision student: DAgger from the shipped teacher (assets/table1/racing/teacher_pa/model_225.pt), as the row was distilled
# (`pafl-vision recipe=racing/student_pa`; experiment racing_student_all).
experiment: racing_student_all
command: pafl-vision
overrides: [student.teacher=assets/table1/racing/teacher_pa/model_225.pt]
stages:
  - name: distill
    stop_when: null
