# Table I, office, the PA vision student: DAgger from the shipped teacher (assets/table1/office/teacher_pa/model_1447.pt), as the row was distilled
# (`pafl-vision recipe=office/student_pa`; experiment office_student_all).
experiment: office_student_all
command: pafl-vision
overrides: [student.teacher=assets/table1/office/teacher_pa/model_1447.pt]
stages:
  - name: distill
    stop_when: null
