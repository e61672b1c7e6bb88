# Batched torch rigid body: rate controller -> allocation -> first-order motors -> rigid body.
name: analytic
dt: 0.02                  # s, control period (50 Hz, as in the paper)
substeps: 4               # physics steps per control step (5 ms each)
