# Table I, racing, the k_pa = 0 vision student: DAgger from the shipped teacher (assets/table1/racing/state_nonpa/model_449.pt), as the row was distilled
# (`pafl-vision recipe=racing/student_nonpa`; experiment racing_student_all).
experiment: racing_student_all
command: pafl-vision
overrides: [student.teacher=assets/table1/racing/state_nonpa/model_449.pt]
stages:
  - name: distill
    stop_when: null
