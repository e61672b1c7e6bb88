"""Checkpoint files: loaded as weights only, written atomically, the newest usable one found.

Every checkpoint pafl reads goes through :func:`load_checkpoint`: ``torch.load(weights_only=True)``, so a file
whose pickle asks for a global (``os.system`` in a ``__reduce__``) is refused before anything runs, with one
message naming the file. rsl-rl's runners load with ``weights_only=False``; :class:`SafeCheckpoints` replaces
their ``load`` (and ``save``, to write atomically) in pafl's subclasses (:mod:`pafl.runner`).

A checkpoint is written to a hidden temporary file beside it, flushed to disk, then renamed over the final name
(:func:`save_atomic`): a process killed during the write leaves the previous checkpoints intact and no
truncated ``model_<it>.pt``.
"""

from __future__ import annotations

import json
import os
import pickle
import sys
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import torch

SELECTION_FILE = "selection.json"  # a run dir's chosen checkpoint (pafl.training.select_checkpoint)


class CheckpointError(ValueError):
    """A checkpoint that cannot be used: damaged, not a torch file, or needing code to load. Names the file."""


def _reason(e: BaseException) -> str:
    """The one informative line of torch's weights-only message (it is a page long)."""
    lines = [s.strip() for s in str(e).splitlines() if s.strip()]
    for s in lines:
        if s.startswith(("Trying to load unsupported", "Unsupported", "Can only build")):
            return s.rstrip(".")
    return (lines[-1] if lines else type(e).__name__).rstrip(".")[:200]


def load_checkpoint(path: str | Path, map_location: str | torch.device | None = None) -> Any:
    """``torch.load(path, weights_only=True)`` with one clear error naming the file.

    Raises:
        FileNotFoundError: no such file.
        CheckpointError: empty, truncated or not a torch file; or it needs more than tensors and plain
            containers to load (a pickled object, a ``__reduce__``): refused, nothing of it runs.
    """
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"checkpoint {p} does not exist")
    if p.stat().st_size == 0:
        raise CheckpointError(f"checkpoint {p} is empty (0 bytes): its write was cut short")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # torch warns about pickle protocols of foreign files
            return torch.load(p, map_location=map_location, weights_only=True)
    except pickle.UnpicklingError as e:
        why = _reason(e)
        if "GLOBAL" in why or "global" in why or "build" in why:
            raise CheckpointError(f"checkpoint {p} refused: it needs more than weights to load ({why}); pafl loads "
                                  f"checkpoints with weights_only=True and runs nothing from them") from None
        raise CheckpointError(f"checkpoint {p} is not a torch checkpoint or is damaged ({why})") from None
    except (EOFError, RuntimeError, OSError, ValueError, KeyError, IndexError) as e:
        if not _zip_magic(p):  # torch's files are zip archives: bytes that do not start as one are another file
            raise CheckpointError(f"checkpoint {p} is not a torch checkpoint or is damaged ({_reason(e)})") from None
        raise CheckpointError(f"checkpoint {p} is damaged or truncated ({_reason(e)})") from None


def _zip_magic(p: Path) -> bool:
    """Whether the file begins as a zip archive does (``PK\\x03\\x04``), as every ``torch.save`` file does."""
    with open(p, "rb") as f:
        return f.read(4) == b"PK\x03\x04"


def save_atomic(obj: Any, path: str | Path) -> Path:
    """``torch.save`` into a hidden temporary file beside ``path``, fsync, then rename over ``path``."""
    p = Path(path)
    tmp = p.with_name(f".{p.name}.{os.getpid()}.tmp")
    try:
        with open(tmp, "wb") as f:
            torch.save(obj, f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, p)
    finally:
        tmp.unlink(missing_ok=True)
    return p


def iteration_of(f: Path) -> int | None:
    """The iteration of ``model_<it>.pt``; None for any other name."""
    stem = f.stem
    if f.suffix != ".pt" or not stem.startswith("model_") or not stem[6:].isdigit():
        return None
    return int(stem[6:])


def run_checkpoints(run_dir: str | Path) -> list[Path]:
    """A run dir's ``model_<it>.pt`` files, oldest first (temporary files and other names left out)."""
    found = [(iteration_of(f), f) for f in Path(run_dir).glob("model_*.pt")]
    return [f for it, f in sorted((x for x in found if x[0] is not None), key=lambda x: x[0])]


def newest_usable(run_dir: str | Path, warn: Callable[[str], None]) -> Path:
    """The newest checkpoint of a run dir that loads; each damaged newer one is skipped with ``warn(message)``.

    A checkpoint refused because it needs code to load is an error, not skipped: it was not cut short, it was
    made that way.
    """
    ckpts = run_checkpoints(run_dir)
    if not ckpts:
        raise FileNotFoundError(f"checkpoint: no model_<it>.pt in run dir {run_dir}")
    for f in reversed(ckpts):
        try:
            load_checkpoint(f)
            return f
        except CheckpointError as e:
            if " refused:" in str(e):
                raise
            warn(f"{e}; skipped, an older checkpoint is used")
    raise CheckpointError(f"checkpoint: every model_<it>.pt in {run_dir} is damaged")


class SafeCheckpoints:
    """Mixin for rsl-rl runners (before the runner class in the bases): weights-only ``load``, atomic ``save``.

    The checkpoint dict is rsl-rl's (``alg.save()`` plus ``iter`` and ``infos``); ``infos`` holds pafl's own
    state (:meth:`checkpoint_infos`: the curriculum's), given back to :meth:`restore_infos` on load.
    """

    def save(self, path: str, infos: dict | None = None) -> None:
        state = self.alg.save()
        state["iter"] = self.current_learning_iteration
        state["infos"] = {**self.checkpoint_infos(), **(infos or {})}
        save_atomic(state, path)
        self.logger.save_model(path, self.current_learning_iteration)

    def load(self, path: str, load_cfg: dict | None = None, strict: bool = True,
             map_location: str | None = None) -> dict | None:
        state = load_checkpoint(path, map_location=map_location)
        if not isinstance(state, dict) or "iter" not in state:
            raise CheckpointError(f"checkpoint {path} is not an rsl-rl runner checkpoint (no 'iter')")
        try:
            if self.alg.load(state, load_cfg, strict):
                self.current_learning_iteration = int(state["iter"])
        except (KeyError, RuntimeError) as e:
            raise CheckpointError(f"checkpoint {path} does not fit this policy ({_reason(e)})") from None
        infos = state.get("infos")
        self.restore_infos(infos if isinstance(infos, dict) else {})
        return infos

    def checkpoint_infos(self) -> dict[str, Any]:
        """pafl state saved beside the weights (the base: none)."""
        return {}

    def restore_infos(self, infos: dict[str, Any]) -> None:
        """Take back what :meth:`checkpoint_infos` saved (the base: nothing)."""


def latest_checkpoint(path: str | Path) -> Path:
    """A checkpoint file, or the newest ``model_<it>.pt`` of a run dir."""
    p = Path(path)
    if p.is_file():
        return p
    if p.is_dir():
        ckpts = run_checkpoints(p)
        if ckpts:
            return ckpts[-1]
        raise FileNotFoundError(f"checkpoint: no model_<it>.pt in run dir {p}")
    raise FileNotFoundError(f"checkpoint {p} does not exist")


def resume_checkpoint(path: str | Path) -> Path:
    """``train.resume``: a checkpoint file (it must load), or a run dir's newest checkpoint that loads, each
    damaged newer one skipped with a warning naming it (a run killed while writing one)."""
    p = Path(path)
    if p.is_dir():
        return newest_usable(p, warn=lambda m: print(f"pafl-train: warning: {m}", file=sys.stderr))
    load_checkpoint(p)
    return p


def run_checkpoint(path: str | Path) -> Path:
    """A checkpoint file; or a run dir's selected checkpoint (``selection.json``, written by
    :func:`pafl.training.select_checkpoint`), else its newest ``model_<it>.pt``."""
    p = Path(path)
    sel = p / SELECTION_FILE
    if p.is_dir() and sel.is_file():
        chosen = p / json.loads(sel.read_text())["checkpoint"]
        if not chosen.is_file():
            raise FileNotFoundError(f"{sel} selects {chosen.name}, which is not in {p}")
        return chosen
    return latest_checkpoint(p)
