# Vision student: none (teacher runs). `student: mlp` for the vision pipeline (pafl-vision).
name: none
