"""Latency of the vision student at batch 1: pre-processing and network inference, timed separately.

* Pre-processing: one camera frame ``(H, W)`` z-depth in metres and the state (v, q) -> network inputs
  (range scaling and clipping, batch/channel dims, R(q)): :func:`preprocess_numpy` (the same numbers as
  :meth:`StudentPolicy.preprocess`, at a fraction of its many small torch ops' cost), handed to torch
  without a copy for the torch backends.
* Inference: inputs -> 4 actions (encoder, normaliser, MLP).

Backends: ``eager`` (PyTorch), ``torchscript`` (traced and frozen), ``onnx`` (exported with
``torch.onnx``, run by ONNX Runtime; skipped with a reason where onnx/onnxruntime are missing).
A recurrent student (``student: gru``) is exported with its hidden state as an explicit input and output:
inputs ``depth, state, h``, outputs ``action, h_out`` (``h`` of shape ``(layers, 1, rnn_hidden_dim)``,
zeros at an episode's first step; the caller feeds ``h_out`` back). Exporting it without ``h`` fails
(:func:`export_inputs`). Each
component is timed per call with ``perf_counter_ns`` over ``calls`` calls after ``warmup`` calls, on
``threads`` threads; medians and standard deviations in ms.
"""

from __future__ import annotations

import json
import statistics
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import torch

from pafl.vision.student import StudentPolicy, preprocess_numpy

BACKENDS = ("eager", "torchscript", "onnx")
PAPER_ROWS = [("Pre-processing", 0.23, 0.04, 16.3), ("NN inference", 1.18, 0.08, 83.7)]  # Table II, "Ours"
PAPER_TOTAL_MS = 1.41


def _time(fn: Callable[[], Any], calls: int, warmup: int) -> list[float]:
    for _ in range(warmup):
        fn()
    out = []
    for _ in range(calls):
        t = time.perf_counter_ns()
        fn()
        out.append((time.perf_counter_ns() - t) * 1e-6)
    return out


def _stats(samples: list[float]) -> dict[str, float]:
    return {"median_ms": statistics.median(samples), "mean_ms": statistics.fmean(samples),
            "std_ms": statistics.pstdev(samples), "p99_ms": float(np.percentile(samples, 99))}


def export_inputs(student: StudentPolicy, *inputs: torch.Tensor) -> tuple[torch.Tensor, ...]:
    """The example inputs an export traces: ``(x, state)`` for a feed-forward student, ``(x, state, h)`` for a
    recurrent one; anything else fails with what is missing."""
    want = 3 if student.is_recurrent else 2
    if len(inputs) != want:
        if student.is_recurrent:
            raise ValueError(f"student {student.name}: a recurrent student is exported with its hidden state: "
                             f"inputs (depth, state, h), h of shape ({student.rnn_num_layers}, 1, "
                             f"{student.rnn_hidden_dim}) (student.rnn_num_layers, student.rnn_hidden_dim); got "
                             f"{len(inputs)} input(s)")
        raise ValueError(f"student {student.name}: exported with inputs (depth, state); got {len(inputs)}")
    return tuple(inputs)


def example_inputs(student: StudentPolicy, x: torch.Tensor, state: torch.Tensor) -> tuple[torch.Tensor, ...]:
    """``(x, state)``, and a zero hidden state for a recurrent student."""
    return (x, state, student.initial_state(1)) if student.is_recurrent else (x, state)


def torch_backend(student: StudentPolicy, kind: str, export_dir: Path | None, *inputs: torch.Tensor) -> Callable:
    """``(*inputs) -> action`` (recurrent: ``(action, h_out)``) for ``eager`` or ``torchscript`` (the traced,
    frozen module is saved)."""
    student = student.eval()
    inputs = export_inputs(student, *inputs)
    if kind == "eager":
        return student
    traced = torch.jit.freeze(torch.jit.trace(student, inputs))
    if export_dir is not None:
        traced.save(str(export_dir / "student.torchscript.pt"))
    return traced


def onnx_session(student: StudentPolicy, export_dir: Path, *inputs: torch.Tensor):
    """Export to ``student.onnx`` and open a one-thread ONNX Runtime session (ImportError where missing)."""
    import onnxruntime as ort

    inputs = tuple(t.clone() for t in export_inputs(student, *inputs))  # normal tensors, not inference-mode ones
    path = export_dir / "student.onnx"
    names = (["depth", "state", "h"], ["action", "h_out"]) if student.is_recurrent else (["depth", "state"], ["action"])
    with torch.no_grad():
        torch.onnx.export(student.eval(), inputs, str(path), input_names=names[0], output_names=names[1],
                          opset_version=18, dynamo=False)
    opts = ort.SessionOptions()
    opts.intra_op_num_threads = 1
    opts.inter_op_num_threads = 1
    opts.execution_mode = ort.ExecutionMode.ORT_SEQUENTIAL
    opts.graph_optimization_level = ort.GraphOptimizationLevel.ORT_ENABLE_ALL
    return ort.InferenceSession(str(path), opts, providers=["CPUExecutionProvider"])


def backend_calls(student: StudentPolicy, kind: str, frame: np.ndarray, own: np.ndarray, quat: np.ndarray,
                  export: Path | None) -> tuple[Callable[[], Any], Callable[[], Any], np.ndarray]:
    """``(preprocess, inference, action)`` of one backend: two zero-argument calls to time and the action.

    ``own``: ``(10,)`` v (3), omega (3), last action (4); ``quat``: ``(4,)``."""
    vel, omega, last = own[:3], own[3:6], own[6:10]
    args = (torch.from_numpy(frame), torch.from_numpy(vel), torch.from_numpy(quat), torch.from_numpy(omega),
            torch.from_numpy(last))
    with torch.inference_mode():
        inputs = example_inputs(student, *student.preprocess(*args))

    def pre():
        xn, sn = preprocess_numpy(frame, vel, quat, student.max_range, omega, last)
        return torch.from_numpy(xn), torch.from_numpy(sn)

    if kind == "onnx":
        if export is None:
            raise RuntimeError("onnx needs an export dir")
        sess = onnx_session(student, export, *inputs)
        feed = dict(zip(("depth", "state", "h"), (t.numpy() for t in inputs)))
        return (lambda: preprocess_numpy(frame, vel, quat, student.max_range, omega, last),
                lambda: sess.run(None, feed), np.concatenate([o.reshape(-1) for o in sess.run(None, feed)]))
    with torch.inference_mode():
        net = torch_backend(student, kind, export, *inputs)
        out = _flat(net(*inputs))

    def inf():
        with torch.inference_mode():
            return net(*inputs)

    return pre, inf, out


def _flat(out) -> np.ndarray:
    """An action, or a recurrent student's ``(action, h_out)``, as one flat array (to compare backends)."""
    parts = out if isinstance(out, tuple) else (out,)
    return np.concatenate([p.detach().numpy().reshape(-1) for p in parts])


def measure(student: StudentPolicy, frame: np.ndarray, own: np.ndarray, quat: np.ndarray, calls: int = 1000,
            warmup: int = 200, threads: int = 1, backends: tuple[str, ...] = BACKENDS,
            export_dir: str | Path | None = None) -> list[dict[str, Any]]:
    """One row per backend and component (``preprocess``, ``inference``), or a ``skipped`` row with a reason.

    Args:
        frame: ``(H, W)`` float32 z-depth in metres (a camera frame). own: ``(10,)`` v (m/s), omega (rad/s),
            last action. quat: ``(4,)``.
    """
    torch.set_num_threads(threads)
    export = Path(export_dir) if export_dir is not None else None
    if export is not None:
        export.mkdir(parents=True, exist_ok=True)
    student = student.eval()
    ref = backend_calls(student, "eager", frame, own, quat, None)[2]
    rows: list[dict[str, Any]] = []
    base = {"batch": 1, "threads": threads, "calls": calls, "warmup": warmup}
    for kind in backends:
        try:
            pre, inf, out = backend_calls(student, kind, frame, own, quat, export)
        except (ImportError, RuntimeError) as e:
            rows.append({"metric": "latency", "backend": kind, "component": "skipped", "reason": str(e)[:200]})
            continue
        err = float(np.abs(np.asarray(out) - ref).max())
        for comp, fn in (("preprocess", pre), ("inference", inf)):
            rows.append({"metric": "latency", "backend": kind, "component": comp, **_stats(_time(fn, calls, warmup)),
                         **base, "max_abs_diff_vs_eager": err})
    return rows


def markdown_table(rows: list[dict[str, Any]]) -> str:
    """A table shaped like the paper's Table II (medians here; the paper's μ is a mean)."""
    names = {"eager": "pafl student, eager PyTorch", "torchscript": "pafl student, TorchScript",
             "onnx": "pafl student, ONNX Runtime"}
    comp_names = {"preprocess": "Pre-processing", "inference": "NN inference"}
    lines = ["| Method | Components | median [ms] | σ [ms] | Share [%] | Total Proc. Latency [ms] |",
             "|---|---|---|---|---|---|"]
    for i, (c, mu, sd, share) in enumerate(PAPER_ROWS):
        lines.append(f"| {'Ours (paper, Table II, μ = mean)' if i == 0 else ''} | {c} | {mu:.2f} | {sd:.2f} | "
                     f"{share:.1f} | {f'{PAPER_TOTAL_MS:.2f}' if i == 0 else ''} |")
    for kind in dict.fromkeys(r["backend"] for r in rows):
        mine = [r for r in rows if r["backend"] == kind]
        if mine[0]["component"] == "skipped":
            lines.append(f"| {names.get(kind, kind)} | skipped: {mine[0]['reason']} | | | | |")
            continue
        total = sum(r["median_ms"] for r in mine)
        for i, r in enumerate(mine):
            lines.append(f"| {names.get(kind, kind) if i == 0 else ''} | {comp_names[r['component']]} | "
                         f"{r['median_ms']:.3f} | {r['std_ms']:.3f} | {100 * r['median_ms'] / total:.1f} | "
                         f"{f'{total:.3f}' if i == 0 else ''} |")
    threads = next((r["threads"] for r in rows if "threads" in r), 1)
    calls = next((r["calls"] for r in rows if "calls" in r), 0)
    return "\n".join(lines) + f"\n\nBatch 1, {threads} thread(s), {calls} timed calls per component after warm-up.\n"


def write(rows: list[dict[str, Any]], out_dir: str | Path) -> tuple[Path, Path]:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    (out / "latency.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    (out / "latency.md").write_text(markdown_table(rows))
    return out / "latency.jsonl", out / "latency.md"
