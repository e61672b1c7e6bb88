# Table I, racing_mw, the k_pa = 0 vision student: DAgger from the shipped teacher (assets/table1/racing_mw/state_nonpa/model_775.pt), as the row was distilled
# (`pafl-vision recipe=racing_mw/student_nonpa`; experiment racing_mw_student).
experiment: racing_mw_student
command: pafl-vision
overrides: [student.teacher=assets/table1/racing_mw/state_nonpa/model_775.pt]
stages:
  - name: distill
    stop_when: null
