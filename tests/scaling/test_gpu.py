"""The GPU path (marker ``gpu``; ``tests/gpu_check.sh`` runs these): the env's dynamics, geometry and rewards,
the torch depth camera and training on a CUDA device, checked against the CPU.

``PAFL_GPU_TEST_DEVICE=cpu pytest -m gpu tests/scaling/test_gpu.py`` runs the same tests on the CPU with the
torch kernels CUDA uses, to check them where no GPU is available.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import torch

from pafl.scaling_bench import count_host_syncs
from tests.helpers import composed

DEVICE = os.environ.get("PAFL_GPU_TEST_DEVICE", "cuda")
pytestmark = [pytest.mark.gpu,
              pytest.mark.skipif(DEVICE.startswith("cuda") and not torch.cuda.is_available(), reason="needs CUDA")]
BIN = Path(sys.executable).parent
REPO = Path(__file__).resolve().parents[2]
BULK_COPIES = ("cpu", "numpy", "tolist")  # per-env data to the host (scalar syncs are counted, not refused)


def _env(device: str, n: int = 512, experiment: str = "columns_teacher"):
    from pafl.experiment import build_env

    env = build_env(dict(composed(f"experiment={experiment}", "logger=none", f"device={device}")), num_envs=n)
    if device == "cpu":
        env.world.geometry.fast = False  # the torch kernels, as on CUDA
    return env


@pytest.mark.parametrize("experiment", ["columns_teacher", "racing_mw_teacher"])
def test_env_steps_on_the_device_with_no_bulk_host_copies(experiment):
    env = _env(DEVICE, experiment=experiment)
    n = env.num_envs
    g = torch.Generator(device=DEVICE).manual_seed(0)
    act = lambda: env.dyn.hover_action(n) + 0.3 * torch.randn(n, 4, generator=g, device=DEVICE)  # noqa: E731
    for _ in range(5):
        obs, rew, dones, extras = env.step(act())
    for t in (obs["teacher"], rew, dones, env.dyn.state.pos, env.world.geometry.cylinders, env.s, env.gamma_s):
        assert t.device.type == torch.device(DEVICE).type
    assert torch.isfinite(obs["teacher"]).all() and torch.isfinite(rew).all()
    syncs = count_host_syncs(lambda: env.step(act()), 40)
    bulk = {k: v for k, v in syncs.items() if k.split()[0] in BULK_COPIES and "curricula/" not in k}
    assert not bulk, f"per-step copies of env data to the host: {bulk}"
    # scalar syncs outside the curricula: 11 per step in flight_env once episodes end every step, + ~1.25 for ring
    # gates (docs/scaling.md); a new one in the step shows up here
    assert sum(v for k, v in syncs.items() if "curricula/" not in k) <= 14, syncs


def test_torch_depth_camera_on_the_device_matches_the_cpu_kernel():
    from pafl.sensors.depth import DepthCamera

    env = _env(DEVICE, n=64, experiment="columns_teacher")
    pos, quat = env.dyn.state.pos, env.dyn.state.quat
    if DEVICE != "cpu":
        assert DepthCamera(env.world.geometry, backend="auto").backend == "torch"  # numba has no CUDA kernel here
    on_dev = DepthCamera(env.world.geometry, backend="torch").render(pos, quat, noise=False)
    ref = DepthCamera(env.world.geometry.to("cpu"), backend="numba").render(pos.cpu(), quat.cpu(), noise=False)
    assert on_dev.device.type == torch.device(DEVICE).type
    assert torch.allclose(on_dev.cpu(), ref, atol=1e-3)


def test_geometry_queries_on_the_device_match_the_cpu_kernels():
    env = _env(DEVICE, n=8)
    geo = env.world.geometry
    g = torch.Generator().manual_seed(1)
    a = torch.rand(4096, 3, generator=g) * torch.tensor([20.0, 20.0, 4.0]) - torch.tensor([10.0, 10.0, 0.0])
    b = a + torch.randn(4096, 3, generator=g)
    cpu = geo.to("cpu")
    cpu.fast = True
    assert torch.allclose(geo.sdf(a.to(DEVICE)).cpu(), cpu.sdf(a), atol=1e-4)
    assert torch.equal(geo.segment_clear(a.to(DEVICE), b.to(DEVICE), 0.15).cpu(), cpu.segment_clear(a, b, 0.15))


def _run(cmd: list[str], cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "WANDB_MODE": "offline", "PAFL_CONFIG_DIR": str(REPO / "configs")}
    p = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, f"{cmd}:\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}"
    return p


TINY = ["experiment=columns_teacher", "logger=none", "num_envs=1024", "algo.num_steps_per_env=16",
        "train.max_iterations=3", "train.validate_runs=2", "algo.save_interval=2"]


def test_training_on_the_device(tmp_path):
    d = tmp_path / "run"
    _run([str(BIN / "pafl-train"), *TINY, f"device={DEVICE}", f"hydra.run.dir={d}"], tmp_path)
    ckpt = torch.load(d / "model_2.pt", map_location="cpu")
    assert all(torch.isfinite(v).all() for v in ckpt["actor_state_dict"].values() if v.is_floating_point())
    assert len(json.loads((d / "validation.json").read_text())) == 2


@pytest.mark.skipif(DEVICE.startswith("cuda") and torch.cuda.device_count() < 2, reason="needs 2 GPUs")
def test_torchrun_two_processes_on_the_device(tmp_path):
    d = tmp_path / "ddp"
    _run([str(BIN / "torchrun"), "--standalone", "--nproc_per_node=2", str(BIN / "pafl-train"), *TINY,
          f"device={DEVICE.split(':')[0]}", f"hydra.run.dir={d}"], tmp_path)
    rec = json.loads((d / "distributed.json").read_text())
    assert rec["backend"] == ("nccl" if DEVICE.startswith("cuda") else "gloo")
    assert rec["max_parameter_spread"] == 0.0
