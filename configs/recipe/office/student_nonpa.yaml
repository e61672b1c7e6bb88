# Table I, office, the k_pa = 0 vision student: DAgger from the shipped teacher (assets/table1/office/state_nonpa/model_1197.pt), as the row was distilled
# (`pafl-vision recipe=office/student_nonpa`; experiment office_student_all).
experiment: office_student_all
command: pafl-vision
overrides: [student.teacher=assets/table1/office/state_nonpa/model_1197.pt]
stages:
  - name: distill
    stop_when: null
