# Table I, Racing, PA teacher: one stage from scratch with r_pa in its penalty form (racing_teacher).
experiment: racing_teacher
stages:
  - name: pa
    stop_when: {success: 0.95, checkpoints: 5}
