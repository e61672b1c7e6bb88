# Drawn forest (world=drawn_forest), PA vision student: DAgger from the shipped PA teacher that perceives
# (configs/recipe/forest/teacher_pa.yaml) over the training layouts, validated on the validation layouts after every
# round (the best round kept); `pafl-vision recipe=forest/student_pa`, then pafl-generalise on the test layouts.
experiment: drawn_student
command: pafl-vision
overrides: [world=drawn_forest, student.teacher=assets/generalise/forest/teacher_pa/model_1084.pt]
stages:
  - name: distill
    stop_when: null
