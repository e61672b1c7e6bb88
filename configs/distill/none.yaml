# Distillation strategy (teacher -> vision student): none.
name: none
