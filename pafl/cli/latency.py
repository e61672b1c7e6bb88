"""``pafl-latency <student dir | student checkpoint | vision run dir>``: Table II-shaped latency of a student.

Times pre-processing and network inference separately at batch 1 on one thread (``--threads``), over
``--calls`` calls after ``--warmup``, for eager PyTorch, TorchScript and ONNX Runtime (where installed).
Prints JSON lines and a Markdown table; writes ``latency.jsonl``, ``latency.md`` and the exported
policies to ``--out`` (default ``<student dir>/latency``). A recurrent student (``student: gru``) is exported
and timed with its hidden state as an explicit input and output (inputs ``depth, state, h``). The input
frame is a stored camera frame when the run's ``data/`` is beside the student, else a synthetic one.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from pafl.checkpoints import latest_checkpoint
from pafl.cli.common import USER_ERRORS, report_error
from pafl.vision.data import FrameStore
from pafl.vision.latency import BACKENDS, markdown_table, measure, write
from pafl.vision.student import load_student


def _student_checkpoint(path: str) -> Path:
    p = Path(path)
    if p.is_dir() and (p / "student").is_dir():  # a pafl-vision run dir
        p = p / "student"
    return latest_checkpoint(p)


def _frame(ckpt: Path, height: int, width: int, max_range: float):
    """A camera frame ``(H, W)``, ``own`` state (v, omega, last action) and quaternion, and where they came from."""
    for root in (ckpt.parent.parent / "data", ckpt.parent / "data"):
        if (root / "index.json").is_file():
            store = FrameStore(root)
            i = len(store) // 2
            depth = store.load("depth")[i, 0].astype(np.float32)
            st = store.load("student")[i]
            own = np.concatenate((st[:3], st[12:19])).astype(np.float32)
            return depth, own, store.load("pose")[i, 3:].astype(np.float32), f"stored frame {i} of {root}"
    g = np.random.default_rng(0)
    depth = g.uniform(0.5, max_range, size=(height, width)).astype(np.float32)
    own = np.array([0.0, 8.0, 0.0, 0.1, -0.2, 0.0, 0.5, 0.0, 0.1, 0.0], np.float32)
    return depth, own, np.array([1.0, 0.0, 0.0, 0.0], np.float32), "synthetic frame"


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="pafl-latency", description=__doc__.splitlines()[0])
    ap.add_argument("student", help="student dir (model_<k>.pt), a student checkpoint, or a pafl-vision run dir")
    ap.add_argument("--calls", type=int, default=1000, help="timed calls per component (after warm-up)")
    ap.add_argument("--warmup", type=int, default=200)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--backends", nargs="*", default=["eager", "torchscript", "onnx"])
    ap.add_argument("--out", default=None, help="output folder (default: <student dir>/latency)")
    args = ap.parse_args(argv)

    try:
        unknown = set(args.backends) - set(BACKENDS)
        if unknown:
            raise ValueError(f"unknown backend(s) {sorted(unknown)}; choose from {', '.join(BACKENDS)}")
        ckpt = _student_checkpoint(args.student)
        student, meta = load_student(ckpt)
        frame, own, quat, source = _frame(ckpt, meta["height"], meta["width"], meta["max_range"])
        out = Path(args.out) if args.out else ckpt.parent / "latency"
        rows = measure(student, frame, own, quat, calls=args.calls, warmup=args.warmup, threads=args.threads,
                       backends=tuple(args.backends), export_dir=out)
    except USER_ERRORS as e:
        raise report_error("pafl-latency", e) from None
    for r in rows:
        print(json.dumps({**r, "checkpoint": str(ckpt), "student": meta.get("student", "mlp"), "input": source}))
    write(rows, out)
    print(markdown_table(rows))
    print(f"pafl-latency: {out}/latency.md, {out}/latency.jsonl")


if __name__ == "__main__":
    main()
