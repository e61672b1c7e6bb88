# rsl-rl's DistillationRunner: the student (pafl.vision.rsl_student:RslVisionStudent) flies, the teacher labels.
name: rsl_distillation
iterations: 50               # runner iterations of student.collect.num_envs x num_steps_per_env steps
num_steps_per_env: 32
num_learning_epochs: 1
gradient_length: 8           # batches (env steps) accumulated per gradient step
learning_rate: 1.0e-3
max_grad_norm: 1.0
loss_type: mse
init_std: 0.05               # fixed exploration noise of the student's actions while collecting
bc_epochs: 10                # behaviour cloning on the teacher-flown frames first (0: none)
