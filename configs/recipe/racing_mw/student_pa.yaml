# Table I, racing_mw, the PA vision student: DAgger from the shipped teacher (assets/table1/racing_mw/teacher_pa/model_600.pt), as the row was distilled
# (`pafl-vision recipe=racing_mw/student_pa`; experiment racing_mw_student).
experiment: racing_mw_student
command: pafl-vision
overrides: [student.teacher=assets/table1/racing_mw/teacher_pa/model_600.pt]
stages:
  - name: distill
    stop_when: null
