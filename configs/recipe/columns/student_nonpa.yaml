# Table I, columns, the k_pa = 0 vision student: DAgger from the shipped teacher (assets/table1/columns/state_nonpa/model_175.pt), as the row was distilled
# (`pafl-vision recipe=columns/student_nonpa`; experiment columns_student_all).
experiment: columns_student_all
command: pafl-vision
overrides: [student.teacher=assets/table1/columns/state_nonpa/model_175.pt]
stages:
  - name: distill
    stop_when: null
