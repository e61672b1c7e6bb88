# Drawn forest (world=drawn_forest), k_pa = 0 vision student: the PA student's recipe distilled from the shipped k_pa = 0
# teacher (configs/recipe/forest/state_nonpa.yaml); `pafl-vision recipe=forest/student_nonpa`.
experiment: drawn_student
command: pafl-vision
overrides: [world=drawn_forest, student.teacher=assets/generalise/forest/state_nonpa/model_837.pt]
stages:
  - name: distill
    stop_when: null
