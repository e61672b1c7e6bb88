"""Where a pafl job runs: Hydra launcher plugins, threads per job, torchrun's worker processes.

Sweeps (``-m``) run on Hydra's launchers: ``basic`` (one job after another), ``joblib`` (parallel processes on
this machine, hydra-joblib-launcher), ``submitit_local`` / ``submitit_slurm`` (hydra-submitit-launcher) and
``slurm`` (``configs/hydra/launcher/slurm.yaml``: ``submitit_slurm`` with pafl's documented settings).
:func:`check_launcher` stops a run whose launcher plugin is missing before anything starts;
:func:`apply_job_threads` gives each job of a parallel sweep its share of the cores, so that two jobs
on two cores do not each start a pool of two threads. :func:`torchrun_overrides` keeps Hydra's files of
torchrun's ranks other than 0 out of rank 0's run dir.
"""

from __future__ import annotations

import importlib.util
import os
import re
import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import torch

from pafl.compose import sweep_overrides as sweep_overrides  # a sweep's launcher overrides (library: Table III uses it)

# launcher option -> (module the plugin installs, the PyPI package that has it)
PLUGINS = {
    "joblib": ("hydra_plugins.hydra_joblib_launcher", "hydra-joblib-launcher"),
    "submitit_local": ("hydra_plugins.hydra_submitit_launcher", "hydra-submitit-launcher"),
    "submitit_slurm": ("hydra_plugins.hydra_submitit_launcher", "hydra-submitit-launcher"),
    "slurm": ("hydra_plugins.hydra_submitit_launcher", "hydra-submitit-launcher"),  # configs/hydra/launcher/slurm.yaml
    "ray": ("hydra_plugins.hydra_ray_launcher", "hydra-ray-launcher"),
    "rq": ("hydra_plugins.hydra_rq_launcher", "hydra-rq-launcher"),
}
_LAUNCHER_ARG = re.compile(r"^\+{0,2}hydra/launcher=(.*)$")
TEMP_RUN_DIR_PREFIX = "pafl-rank"


def launcher_choice(argv: Sequence[str]) -> str | None:
    """The ``hydra/launcher=<name>`` of a command line (the last one wins, as in Hydra), else None."""
    names = [m.group(1) for a in argv if (m := _LAUNCHER_ARG.match(a))]
    return names[-1] if names else None


def available_launchers(config_dir: str | Path) -> list[str]:
    """Launcher options Hydra can compose here: its own, the installed plugins', and ``<config_dir>/hydra/launcher``."""
    names = {"basic"} | {p.stem for p in Path(config_dir, "hydra", "launcher").glob("*.yaml")}
    names |= {n for n, (module, _) in PLUGINS.items() if _installed(module)}
    return sorted(names)


def _installed(module: str) -> bool:
    try:
        return importlib.util.find_spec(module) is not None
    except ModuleNotFoundError:
        return False


def check_launcher(name: str | None, config_dir: str | Path) -> None:
    """Stop before any work when ``hydra/launcher=<name>`` cannot be composed.

    Raises:
        ValueError: one line naming ``hydra/launcher=<name>``, the package to install and what is available.
    """
    if name is None:
        return
    if name in PLUGINS and not _installed(PLUGINS[name][0]):
        package = PLUGINS[name][1]
        raise ValueError(f"hydra/launcher={name}: the launcher plugin {package} is not installed (`make install` "
                         f"installs the pinned one, or pip install {package}); available here: "
                         f"{', '.join(available_launchers(config_dir))}")
    if name not in PLUGINS and name not in available_launchers(config_dir):
        raise ValueError(f"hydra/launcher={name}: no such launcher; available here: "
                         f"{', '.join(available_launchers(config_dir))}")


def job_threads(launcher: Mapping[str, Any], cpus: int, env: Mapping[str, str]) -> int | None:
    """Intra-op threads for one job of a sweep, or None to leave torch's default.

    - ``OMP_NUM_THREADS`` set (by the user, or by joblib's loky workers: ``cpus // n_jobs``): that.
    - a submitit launcher with ``cpus_per_task``: that; ``SLURM_CPUS_PER_TASK`` on a SLURM node.
    - joblib: ``cpus // n_jobs`` (``n_jobs: -1`` is one job per core).
    - submitit_local without ``cpus_per_task``: 1 (it starts every job of the sweep at once).
    - basic (jobs one after another): None.
    """
    if env.get("OMP_NUM_THREADS"):
        return max(1, int(env["OMP_NUM_THREADS"]))
    target = str(launcher.get("_target_", ""))
    if "submitit" in target.lower():
        if launcher.get("cpus_per_task"):
            return int(launcher["cpus_per_task"])
        if env.get("SLURM_CPUS_PER_TASK"):
            return int(env["SLURM_CPUS_PER_TASK"])
        return 1
    if "joblib" in target.lower():
        n_jobs = int(launcher.get("n_jobs") or -1)
        n_jobs = cpus if n_jobs < 0 else n_jobs
        return max(1, cpus // max(1, n_jobs))
    return None


def apply_job_threads(launcher: Mapping[str, Any]) -> int | None:
    """Set torch's (and child processes') thread count for this job (:func:`job_threads`)."""
    n = job_threads(launcher, os.cpu_count() or 1, os.environ)
    if n is not None:
        os.environ["OMP_NUM_THREADS"] = str(n)
        torch.set_num_threads(n)
        kind = str(launcher.get("_target_", "")).rsplit(".", 1)[-1]
        if kind and kind != "BasicLauncher":  # a parallel sweep: say what each job got
            print(f"pafl: this job runs torch on {n} thread(s) ({kind}, {os.cpu_count()} cores)", flush=True)
    return n


def torchrun_rank(env: Mapping[str, str] | None = None) -> int | None:
    """torchrun's ``RANK`` when this process is one of several (``WORLD_SIZE > 1``), else None."""
    env = os.environ if env is None else env
    return int(env.get("RANK", "0")) if int(env.get("WORLD_SIZE", "1")) > 1 else None


def torchrun_overrides(argv: Sequence[str], env: Mapping[str, str] | None = None) -> list[str]:
    """Hydra overrides for torchrun's ranks other than 0: no ``.hydra/`` or log file, and a temporary run dir
    (removed after the job), so that rank 0's run dir holds one run. [] in a single process or on rank 0.

    Raises:
        ValueError: ``-m`` under torchrun (one torchrun launch is one data-parallel training).
    """
    rank = torchrun_rank(env)
    if rank is None:
        return []
    if any(a in ("-m", "--multirun") for a in argv):
        raise ValueError("torchrun runs one data-parallel training: drop -m (sweep with hydra/launcher=..., and "
                         "torchrun inside each job)")
    if rank == 0:
        return []
    tmp = tempfile.mkdtemp(prefix=f"{TEMP_RUN_DIR_PREFIX}{rank}-")
    return ["hydra.output_subdir=null", "hydra/job_logging=disabled", "hydra/hydra_logging=disabled",
            f"hydra.run.dir={tmp}"]


def is_temporary_run_dir(run_dir: str | Path) -> bool:
    """Whether ``run_dir`` is one :func:`torchrun_overrides` made."""
    p = Path(run_dir)
    return p.parent == Path(tempfile.gettempdir()) and p.name.startswith(TEMP_RUN_DIR_PREFIX)
