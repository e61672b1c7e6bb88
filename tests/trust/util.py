"""Shared by the CLI tests: running the commands, tiny budgets, and hostile files.

Two ways to run a command. :func:`run` starts it as a shell would (a new interpreter: its import, its exit code,
its signals); :func:`call` runs the same console-script function in this interpreter, with the command's argv,
environment and working directory, and returns the same :class:`subprocess.CompletedProcess`. A new interpreter
costs 7-12 s here (torch, rsl-rl, tensordict's torch._dynamo), so tests whose subject is the message, the exit code
or the files a command writes call it in-process; tests whose subject is the process itself (a kill, a signal, a
plugin on PYTHONPATH, torchrun, wandb's service) run it. That each console script is installed and names the
function called here: ``tests/test_cli.py::test_every_console_script_is_installed_and_loads``.
"""

from __future__ import annotations

import contextlib
import io
import logging
import os
import signal
import subprocess
import sys
import traceback
from importlib.metadata import entry_points
from pathlib import Path

import torch

BIN = Path(sys.executable).parent
REPO = Path(__file__).resolve().parents[2]
TINY = ["experiment=columns_teacher", "logger=none", "num_envs=16", "algo.num_steps_per_env=8",
        "train.max_iterations=2", "algo.save_interval=1", "train.validate_runs=0"]


def cli_env(**extra: str) -> dict[str, str]:
    return {**os.environ, "WANDB_MODE": "offline", "PAFL_CONFIG_DIR": str(REPO / "configs"), "OMP_NUM_THREADS": "1",
            **extra}


def run(cmd: list[str], cwd: Path, check: bool = True, **env: str) -> subprocess.CompletedProcess:
    p = subprocess.run(cmd, cwd=cwd, env=cli_env(**env), capture_output=True, text=True, timeout=300)
    if check and p.returncode != 0:
        raise AssertionError(f"{cmd} failed ({p.returncode}):\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}")
    return p


def console_script(name: str):
    """The function a console script of this install runs (``pafl-train`` -> ``pafl.cli.train:main``)."""
    (ep,) = entry_points(group="console_scripts", name=name)
    return ep.load()


def call(cmd: list[str], cwd: Path, check: bool = True, **env: str) -> subprocess.CompletedProcess:
    """:func:`run`'s command in this interpreter: ``cmd[0]``'s console-script function with ``sys.argv = cmd``, the
    environment of :func:`cli_env` and ``cwd`` as the working directory; stdout and stderr captured, a
    ``SystemExit``'s code as the return code (an uncaught exception: 1, its traceback on stderr, as Python's own
    exit). Whatever the command changed in this process (argv, environment, directory, torch's thread count,
    signal handlers, the root logger's handlers) is put back."""
    main = console_script(Path(cmd[0]).name)
    saved_env, saved_argv, saved_cwd = dict(os.environ), sys.argv, os.getcwd()
    saved_threads, saved_signals = torch.get_num_threads(), {s: signal.getsignal(s) for s in (signal.SIGINT,
                                                                                              signal.SIGTERM)}
    root = logging.getLogger()
    saved_log = (root.level, list(root.handlers))
    out, err = io.StringIO(), io.StringIO()
    code = 0
    os.environ.clear()
    os.environ.update(cli_env(**env))
    sys.argv = [Path(cmd[0]).name, *cmd[1:]]
    os.chdir(cwd)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                main()
            except SystemExit as e:
                code = e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
                if not isinstance(e.code, int | None):
                    print(e.code, file=sys.stderr)
            except Exception:  # noqa: BLE001  (what the interpreter would print before exiting 1)
                traceback.print_exc()
                code = 1
    finally:
        os.chdir(saved_cwd)
        sys.argv = saved_argv
        os.environ.clear()
        os.environ.update(saved_env)
        torch.set_num_threads(saved_threads)
        for s, h in saved_signals.items():
            signal.signal(s, h)
        root.setLevel(saved_log[0])
        root.handlers[:] = saved_log[1]
    p = subprocess.CompletedProcess(cmd, code, out.getvalue(), err.getvalue())
    if check and code != 0:
        raise AssertionError(f"{cmd} failed ({code}):\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}")
    return p


def train(cwd: Path, run_dir: Path, *overrides: str, check: bool = True,
          process: bool = False) -> subprocess.CompletedProcess:
    """``pafl-train`` at the TINY budget into ``run_dir``: in-process (:func:`call`), or as a process."""
    return (run if process else call)([str(BIN / "pafl-train"), *TINY, *overrides, f"hydra.run.dir={run_dir}"],
                                      cwd=cwd, check=check)


class Payload:
    """Unpickling this runs ``touch <marker>``: what a hostile checkpoint would do with a shell."""

    def __init__(self, marker: Path) -> None:
        self.marker = marker

    def __reduce__(self):
        return (os.system, (f"touch {self.marker}",))


def malicious_copy(checkpoint: Path, out: Path, marker: Path) -> Path:
    """``checkpoint`` with a payload in its ``infos`` (the rest loads as weights), written to ``out``."""
    state = torch.load(checkpoint, weights_only=True)
    if "infos" in state:
        state["infos"] = {"note": Payload(marker)}
    else:
        state["info"] = {"note": Payload(marker)}
    torch.save(state, out)
    return out


def visible_lines(text: str) -> list[str]:
    """The non-empty lines a terminal would show: a progress bar erased with ``\r`` leaves nothing."""
    return [s for ln in text.split("\n") if (s := ln.split("\r")[-1]).strip()]


def error_lines(stderr: str) -> list[str]:
    """The lines a CLI left on stderr, less warnings."""
    return [ln for ln in visible_lines(stderr) if "warning" not in ln.lower()]
