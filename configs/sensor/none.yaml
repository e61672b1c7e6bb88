# Sensors rendered during a run: none (a teacher run carries no images).
name: none
