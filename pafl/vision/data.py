"""Depth frames flown by the teacher (or a teacher/student mixture), stored on disk.

A :class:`FrameStore` is a folder of shards plus ``index.json``; a shard is one ``.npy`` file per field,
so a field of every shard opens as a memory map. One record per vehicle and control step:

=================  =============  ==========  ==================================================
field              shape          dtype       meaning
=================  =============  ==========  ==================================================
``depth``          ``(1, H, W)``  float16     z-depth the vehicle saw, metres (what it acted on)
``student``        ``(32,)``      float32     v (m/s, world), R(q) row-major, omega (rad/s, body), last action,
                                              next waypoint/goal minus position (m, world), the route (γ - p,
                                              path point - p, tangent, progress; world frame)
``teacher``        ``(35,)``      float32     the teacher's observation (privileged state)
``pose``           ``(7,)``       float32     position (m, world) and quaternion ``(w, x, y, z)``
``teacher_action`` ``(4,)``       float32     the teacher's deterministic action: the label
``action``         ``(4,)``       float32     the action flown (teacher's or student's)
``from_student``   ``()``         uint8       1 where the student's action was flown
``done``           ``()``         uint8       1 where this step ended an episode
=================  =============  ==========  ==================================================

:func:`collect` flies ``env.num_envs`` vehicles for ``steps`` control steps. Each step, each vehicle flies
the teacher's action with probability ``beta`` and the student's otherwise (DAgger's mixture
``π_i = β π* + (1 - β) π̂_i``); labels are always the teacher's. ``action_noise`` > 0 adds Gaussian noise to
the teacher's flown action (DART, Laskey et al. 2017: the data then shows how the teacher recovers from
small errors; the label stays the clean action). A student with a hidden state is reset where ``done``.

Each call is one *collection*: its shards carry ``collection`` (a running number) and ``num_envs``, and its
records are step-major (record ``t · num_envs + v`` is vehicle ``v`` at step ``t``), so
:meth:`FrameStore.collections` gives every vehicle's stream in time order (what a recurrent student and a
held-out split by vehicle need).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import torch
from tensordict import TensorDict

from pafl.math3d import quat_to_matrix
from pafl.sensors import attach_camera, build_camera  # noqa: F401  (re-exported: the vision pipeline's camera)
from pafl.vision.student import STATE_DIM

Policy = Callable[[TensorDict], torch.Tensor]
INDEX = "index.json"


def record_fields(height: int, width: int, teacher_dim: int = 35) -> dict[str, tuple[tuple[int, ...], str]]:
    """Field name -> (per-record shape, numpy dtype name) of one store."""
    return {"depth": ((1, height, width), "float16"), "student": ((STATE_DIM,), "float32"),
            "teacher": ((teacher_dim,), "float32"), "pose": ((7,), "float32"),
            "teacher_action": ((4,), "float32"), "action": ((4,), "float32"),
            "from_student": ((), "uint8"), "done": ((), "uint8")}


def bytes_per_record(fields: dict[str, tuple[tuple[int, ...], str]]) -> int:
    return int(sum(np.dtype(dt).itemsize * int(np.prod(shape, dtype=np.int64)) for shape, dt in fields.values()))


def human_bytes(n: float) -> str:
    for unit in ("B", "KB", "MB", "GB"):
        if n < 1024 or unit == "GB":
            return f"{n:.1f} {unit}" if unit != "B" else f"{int(n)} B"
        n /= 1024
    return f"{n:.1f} GB"


class FrameStore:
    """Shards of records on disk with a JSON index.

    Args:
        root: the store's folder (created by :meth:`create`, opened otherwise).
    """

    def __init__(self, root: str | Path) -> None:
        self.root = Path(root)
        index = self.root / INDEX
        if not index.is_file():
            raise FileNotFoundError(f"frame store: no {INDEX} in {self.root}")
        self.index = json.loads(index.read_text())
        self.fields = {k: (tuple(v["shape"]), v["dtype"]) for k, v in self.index["fields"].items()}

    @classmethod
    def create(cls, root: str | Path, fields: dict[str, tuple[tuple[int, ...], str]]) -> FrameStore:
        """An empty store at ``root`` (which must not hold a store yet)."""
        root = Path(root)
        if (root / INDEX).exists():
            raise FileExistsError(f"frame store: {root} already holds a store")
        root.mkdir(parents=True, exist_ok=True)
        index = {"fields": {k: {"shape": list(s), "dtype": d} for k, (s, d) in fields.items()}, "shards": []}
        (root / INDEX).write_text(json.dumps(index, indent=1))
        return cls(root)

    def __len__(self) -> int:
        return sum(s["count"] for s in self.index["shards"])

    @property
    def shards(self) -> list[dict[str, Any]]:
        return list(self.index["shards"])

    def write_shard(self, arrays: dict[str, np.ndarray], meta: dict[str, Any] | None = None) -> None:
        """Append one shard: every field, ``count`` records each, with the declared shape and dtype."""
        if set(arrays) != set(self.fields):
            raise ValueError(f"frame store: shard fields {sorted(arrays)} != store fields {sorted(self.fields)}")
        count = len(next(iter(arrays.values())))
        name = f"shard_{len(self.index['shards']):05d}"
        (self.root / name).mkdir()
        for k, (shape, dt) in self.fields.items():
            a = np.asarray(arrays[k])
            if a.shape != (count, *shape):
                raise ValueError(f"frame store: field '{k}' has shape {a.shape}, expected {(count, *shape)}")
            np.save(self.root / name / f"{k}.npy", a.astype(dt, copy=False))
        self.index["shards"].append({"name": name, "count": count, **(meta or {})})
        (self.root / INDEX).write_text(json.dumps(self.index, indent=1))

    def collections(self) -> list[np.ndarray]:
        """Per collection, the record indices as ``(T, num_envs)``: column ``v`` is vehicle ``v``'s stream in time
        order. Shards without collection metadata count as one step of ``count`` vehicles each."""
        out: dict[Any, list[np.ndarray]] = {}
        start = 0
        for i, sh in enumerate(self.index["shards"]):
            n = int(sh.get("num_envs", sh["count"]))
            if sh["count"] % n:
                raise ValueError(f"frame store: shard {sh['name']} holds {sh['count']} records, not steps of {n}")
            key = sh.get("collection", f"shard{i}")
            out.setdefault(key, []).append(np.arange(start, start + sh["count"]).reshape(-1, n))
            start += sh["count"]
        return [np.concatenate(v) for v in out.values()]

    def load(self, field: str, shards: list[int] | None = None) -> np.ndarray:
        """One field of the chosen shards (all by default), concatenated into memory."""
        if field not in self.fields:
            raise KeyError(f"frame store: no field '{field}'; fields: {sorted(self.fields)}")
        ids = range(len(self.index["shards"])) if shards is None else shards
        parts = [np.load(self.root / self.index["shards"][i]["name"] / f"{field}.npy", mmap_mode="r") for i in ids]
        shape, dt = self.fields[field]
        return np.concatenate(parts) if parts else np.zeros((0, *shape), dtype=dt)


def collect(env, teacher: Policy, store: FrameStore, steps: int, student: Policy | None = None,
            beta: float = 1.0, generator: torch.Generator | None = None, meta: dict[str, Any] | None = None,
            progress: bool = True, shard_records: int = 50_000, action_noise: float = 0.0) -> dict[str, float]:
    """Fly ``steps`` control steps of ``env.num_envs`` vehicles and append their records to ``store``.

    Args:
        env: a :class:`~pafl.env.FlightEnv` with a sensor attached (groups ``depth``/``student``).
        teacher: obs -> ``(N, 4)`` labels (and the flown action where the teacher flies).
        store: where the records go (its fields: :func:`record_fields`).
        steps: control steps; ``steps * env.num_envs`` records.
        student: obs -> ``(N, 4)``; needed when ``beta < 1``; its ``reset(done)``, where it has one, is called
            after every step (a recurrent student's hidden state).
        beta: probability, per vehicle and step, that the teacher's action is flown.
        generator: draws the teacher/student choice (None: seeded with 0).
        meta: extra keys of the written shards' index entries (e.g. the DAgger round).
        progress: show a tqdm bar.
        shard_records: at most this many records per shard.
        action_noise: std of the Gaussian noise added to the teacher's flown action (action units; 0: none).

    Returns:
        ``records``, ``episodes`` (ended), ``success_rate`` over ended episodes, ``student_share``.
    """
    from tqdm import tqdm

    if beta < 1.0 and student is None:
        raise ValueError("collect: beta < 1 needs a student policy")
    g = generator or torch.Generator(device=env.device).manual_seed(0)
    n = env.num_envs
    print(f"collect: {n} vehicles x {steps} steps = {n * steps} records x "
          f"{human_bytes(bytes_per_record(store.fields))} = {human_bytes(n * steps * bytes_per_record(store.fields))}"
          f" -> {store.root} (beta {beta:.3f})", flush=True)
    buf: dict[str, list[np.ndarray]] = {k: [] for k in store.fields}
    meta = {**(meta or {}), "collection": 1 + max((int(s.get("collection", -1)) for s in store.shards), default=-1),
            "num_envs": n}
    reset = getattr(student, "reset", None)
    obs = env.get_observations()
    ended = wins = flown_by_student = 0
    shard_steps = max(1, shard_records // n)
    for t in tqdm(range(steps), desc=f"collect beta={beta:.2f}", disable=not progress, leave=False):
        with torch.inference_mode():
            a_teacher = teacher(obs)
            flown, from_student = a_teacher, torch.zeros(n, dtype=torch.bool, device=env.device)
            if action_noise > 0.0:
                flown = a_teacher + action_noise * torch.randn(a_teacher.shape, generator=g, device=env.device)
            if beta < 1.0:
                from_student = torch.rand(n, generator=g, device=env.device) >= beta
                flown = torch.where(from_student[:, None], student(obs), flown)
        st = env.dyn.state
        rec = {"depth": obs["depth"], "student": obs["student"], "teacher": obs["teacher"],
               "pose": torch.cat((st.pos, st.quat), -1), "teacher_action": a_teacher, "action": flown,
               "from_student": from_student}
        obs, _, done, extras = env.step(flown)
        rec["done"] = done.bool()
        if reset is not None:
            reset(rec["done"])
        for k, v in rec.items():
            buf[k].append(v.detach().cpu().numpy().astype(store.fields[k][1]))
        if "episode" in extras:
            ended += int(done.sum())
            wins += int(extras["episode"]["Episode/success"].sum())
        if (t + 1) % shard_steps == 0 or t + 1 == steps:
            store.write_shard({k: np.concatenate(v) for k, v in buf.items()}, meta)
            buf = {k: [] for k in store.fields}
        flown_by_student += int(from_student.sum())
    mine = [i for i in range(len(store.shards)) if store.shards[i]["collection"] == meta["collection"]]
    pose, labels, done = (np.concatenate([store.load(f, [i]) for i in mine])
                          for f in ("pose", "teacher_action", "done"))
    pitch = nose_down_pitch_deg(torch.from_numpy(np.ascontiguousarray(pose[:, 3:])))
    return {"records": n * steps, "episodes": ended, "success_rate": wins / max(1, ended),
            "student_share": flown_by_student / max(1, n * steps), "beta": beta,
            "pitch_deg_quartiles": [round(float(q), 1) for q in torch.quantile(pitch, torch.tensor([0.25, 0.5, 0.75]))],
            "label_step_rms": label_step_rms(labels.reshape(steps, n, 4), done.reshape(steps, n))}


def label_step_rms(labels: np.ndarray, done: np.ndarray) -> list[float]:
    """Per action dimension, the rms of the teacher's label step ``a_t - a_(t-1)`` within episodes (``(T, N, 4)``
    labels clipped to [-1, 1], ``(T, N)`` done flags): how much the teacher dithers, which a student cannot learn
    from what it sees (docs/vision.md, "Students on drawn worlds")."""
    a = np.clip(labels.astype(np.float64), -1.0, 1.0)
    same = ~done[:-1].astype(bool)  # step t -> t + 1 within one episode
    step = (a[1:] - a[:-1])[same]
    return [round(float(v), 3) for v in np.sqrt((step ** 2).mean(0))] if len(step) else [0.0] * 4


def nose_down_pitch_deg(quat: torch.Tensor) -> torch.Tensor:
    """``(N,)`` degrees the body x axis points below the horizon (``(N, 4)`` quaternions ``w, x, y, z``): what a
    camera's mount pitch has to make up for to look ahead (``pitch_deg_quartiles`` of a collection)."""
    return torch.rad2deg(torch.asin((-quat_to_matrix(quat.float())[:, 2, 0]).clamp(-1.0, 1.0)))


def vision_env(cfg: dict[str, Any], num_envs: int, seed: int, case: int | None = None, world=None, camera=None):
    """A collection env: the experiment's env without curriculum (starts around the case start), with
    ``camera`` (None: the configured one) unless the env came with a sensor."""
    import copy

    from pafl.experiment import build_env

    cfg = copy.deepcopy(cfg)
    cfg["curriculum"] = {"name": "none"}
    env = build_env(cfg, num_envs=num_envs, seed=seed, case=case, world=world)
    if env.sensor is None:
        env.attach_sensor(camera if camera is not None else build_camera(cfg, env.world))
    return env
