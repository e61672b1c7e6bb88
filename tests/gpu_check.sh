#!/usr/bin/env bash
# The GPU check of docs/scaling.md, as it is, on a machine with a CUDA device (at most 240 + 3 x 110 s
# = 9.5 minutes by its timeouts):
#   1. the `gpu` tests (tests/scaling/test_gpu.py): env, geometry, torch depth camera and training on cuda,
#      torchrun with NCCL where 2 GPUs are visible;
#   2. `pafl-bench --only device --device cuda` at 4096, 16384 and 65536 envs: env steps/s, host syncs per step,
#      one PPO iteration of the Table I teacher's settings, torch depth frames/s.
# JSON lines and the test log go to $OUT (default runs/gpu_check/<time>); the figures belong in docs/results.md
# with the card's name (the first line printed).
# Usage, from the repository root after `make install` (PyPI's torch 2.13.0 wheel carries CUDA on Linux):
#   tests/gpu_check.sh            # or BIN=/path/to/venv/bin tests/gpu_check.sh
# DEVICE=cpu SIZES="256 512" tests/gpu_check.sh runs the same steps on the CPU (torch kernels), to check the script.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-.venv/bin}
DEVICE=${DEVICE:-cuda}
SIZES=${SIZES:-4096 16384 65536}
OUT=${OUT:-runs/gpu_check/$(date +%Y-%m-%d_%H-%M-%S)}
mkdir -p "$OUT"
export WANDB_MODE=offline
DEVICE=$DEVICE "$BIN/python" - <<'PY' | tee "$OUT/device.txt"
import os, sys, torch
if os.environ["DEVICE"] == "cpu":
    print(f"gpu_check: cpu (torch kernels), torch {torch.__version__}: a check of the script, not GPU figures")
elif not torch.cuda.is_available():
    sys.exit(f"gpu_check: torch {torch.__version__} sees no CUDA device (build CUDA {torch.version.cuda}); "
             "run this on a GPU machine with a CUDA build of torch")
else:
    print(f"gpu_check: {torch.cuda.get_device_name()} x{torch.cuda.device_count()}, torch {torch.__version__}, "
          f"CUDA {torch.version.cuda}")
PY
status=0
PAFL_GPU_TEST_DEVICE=$DEVICE timeout 240 "$BIN/pytest" -q -m gpu tests/scaling/test_gpu.py -p no:cacheprovider 2>&1 \
  | tee "$OUT/tests.log" || { status=1; echo "gpu_check: gpu tests FAILED (the benchmarks still run)"; }
for n in $SIZES; do
  timeout 110 "$BIN/pafl-bench" --only device --device "$DEVICE" --num-envs "$n" --steps 50 --repeats 3 \
    | grep '^{' | tee -a "$OUT/bench.jsonl" || { status=1; echo "gpu_check: pafl-bench at $n envs FAILED"; }
done
echo "gpu_check: done ($([ $status = 0 ] && echo passed || echo FAILED)); $OUT/bench.jsonl, $OUT/tests.log"
exit $status
