# @package hydra.launcher
# pafl's SLURM settings: hydra-submitit-launcher's submitit_slurm, one sweep job per SLURM array task.
# `pafl-train -m hydra/launcher=slurm hydra.launcher.partition=gpu seed=0,1,2 ...` submits the sweep and
# waits for it; each job's run dir is <hydra.sweep.dir>/<hydra.sweep.subdir>, submitit's logs are in
# <hydra.sweep.dir>/.submitit/<job id>/. Every key of submitit_slurm can be set the same way (docs/scaling.md).
defaults:
  - submitit_slurm

partition: null          # SLURM partition (sbatch --partition); null: the cluster's default
account: null            # sbatch --account, where the cluster bills by account
timeout_min: 240         # wall-clock limit of one job, minutes (sbatch --time)
nodes: 1                 # nodes per job
tasks_per_node: 1        # processes per job and node (one training each)
gpus_per_node: 1         # GPUs per job and node; 0 for CPU jobs (then device=cpu)
cpus_per_task: 8         # cores per job: pafl sets torch's thread count to this (pafl.cli.launch)
mem_gb: 32               # memory per job and node, GB
array_parallelism: 16    # at most this many jobs of the sweep run at once (SLURM array %N)
max_num_timeout: 0       # re-queues after a timeout; >0 only with train.resume pointing at the run dir
setup:                   # shell lines run in the job before pafl starts
  - export WANDB_MODE=offline
