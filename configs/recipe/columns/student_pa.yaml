# Table I, columns, the PA vision student: DAgger from the shipped teacher (assets/table1/columns/teacher_pa/model_175.pt), as the row was distilled
# (`pafl-vision recipe=columns/student_pa`; experiment columns_student_all).
experiment: columns_student_all
command: pafl-vision
overrides: [student.teacher=assets/table1/columns/teacher_pa/model_175.pt]
stages:
  - name: distill
    stop_when: null
