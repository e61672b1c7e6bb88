"""Shared CLI plumbing: the console entry point around Hydra, one-line user errors, and failed run directories."""

from __future__ import annotations

import shutil
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from pafl import plugin_configs
from pafl.cli import launch

# composing lives in the library (pafl.compose); the commands and the tests take it from here as well
from pafl.compose import compose as compose
from pafl.compose import config_dir as config_dir
from pafl.compose import load_run_config as load_run_config
from pafl.compose import to_plain as to_plain
from pafl.registry import load_plugins
from pafl.signals import TrainingInterrupted

USER_ERRORS = (KeyError, ValueError, FileNotFoundError, RuntimeError)
RANK_EXIT_DELAY_S = 5.0  # s a torchrun rank other than 0 waits before leaving on a user error (rank 0 reports it)


def print_table(table: Path, line: str) -> None:
    """The Markdown table a command wrote, then one line that says where its results are."""
    print(table.read_text())
    print(line)


def close_progress_bars() -> None:
    """Close every open tqdm bar, so that what is printed next starts on a line of its own."""
    for bar in list(getattr(tqdm, "_instances", ())):
        bar.close()


def error_line(prog: str, e: BaseException) -> str:
    """``<prog>: error: <message>`` on one line (a KeyError's message without its quotes)."""
    msg = e.args[0] if type(e) is KeyError and e.args else str(e)
    return f"{prog}: error: {' '.join(str(msg).split()) or type(e).__name__}"


def report_error(prog: str, e: BaseException, code: int = 2) -> SystemExit:
    """Print :func:`error_line` on its own line of stderr; return the ``SystemExit`` to raise."""
    close_progress_bars()
    sys.stdout.flush()
    print(error_line(prog, e), file=sys.stderr, flush=True)
    return SystemExit(code)


def remove_failed_run_dir(run_dir: str | Path, since: float) -> None:
    """Delete a run dir that holds nothing but what this process wrote before failing (Hydra's ``.hydra/`` and
    log, ``config.yaml``), and its parent when that is left empty. Anything older than ``since`` stays."""
    d = Path(run_dir)
    if not d.is_dir():
        return
    if any(e.name not in (".hydra", "config.yaml") and e.suffix != ".log" for e in d.iterdir()):
        return
    if any(f.stat().st_mtime < since for f in [d, *d.rglob("*")]):
        return
    shutil.rmtree(d, ignore_errors=True)
    try:
        d.parent.rmdir()  # runs/<run_name>/ when this was its only run; fails (and stays) when not empty
    except OSError:
        pass


def hydra_main(prog: str, job: Callable[[dict[str, Any], str], None]) -> Callable[[], None]:
    """A console entry point: compose ``configs/config.yaml`` with the command line (Hydra), run
    ``job(plain config, run dir)``, and turn a user error into one line on stderr and exit code 2 (the run dir
    removed when the job wrote nothing to it); a run stopped by SIGINT/SIGTERM after saving
    (:class:`~pafl.signals.TrainingInterrupted`) into one line and exit code 128 + the signal's number."""
    started = time.time() - 1.0  # file times are coarse

    def _task(cfg: DictConfig) -> None:
        hc = HydraConfig.get()
        launch.apply_job_threads(OmegaConf.to_container(hc.launcher))  # a parallel sweep's share of the cores
        try:
            job(to_plain(cfg), hc.runtime.output_dir)
        except TrainingInterrupted as e:  # saved and closed: one line, exit 128 + signum
            close_progress_bars()
            print(f"{prog}: {e}", file=sys.stderr, flush=True)
            raise SystemExit(128 + e.signum) from None
        except KeyboardInterrupt:
            remove_failed_run_dir(hc.runtime.output_dir, started)
            raise report_error(prog, KeyboardInterrupt("interrupted before anything was saved"), 130) from None
        except USER_ERRORS as e:
            remove_failed_run_dir(hc.runtime.output_dir, started)
            if launch.torchrun_rank() in (None, 0):  # torchrun: every rank fails alike; rank 0 says so once
                raise report_error(prog, e) from None
            # the other ranks leave a moment later: torchrun stops every process as soon as one exits with an
            # error, and a rank that left first could cut rank 0 off before it printed (seen under load)
            time.sleep(RANK_EXIT_DELAY_S)
            raise SystemExit(2) from None
        finally:
            if launch.is_temporary_run_dir(hc.runtime.output_dir):  # torchrun's ranks other than 0
                shutil.rmtree(hc.runtime.output_dir, ignore_errors=True)

    def main() -> None:
        try:  # a missing launcher plugin, -m under torchrun: one line before Hydra starts
            launch.check_launcher(launch.launcher_choice(sys.argv[1:]), config_dir())
            sys.argv += launch.torchrun_overrides(sys.argv[1:])
            plugin_configs.register()  # plugins' config groups on the search path
            load_plugins()  # plugins' components, before anything is built (a broken plugin: one line)
        except (ValueError, KeyError) as e:
            print(f"{prog}: error: {e}", file=sys.stderr)
            raise SystemExit(2) from None
        hydra.main(config_path=config_dir(), config_name="config", version_base="1.3")(_task)()

    return main
