"""The vision student: frozen encoder -> normalised z ⊕ vehicle state -> MLP -> the teacher's 4 actions.

Inputs are the env's groups ``depth`` ``(N, 1, H, W)`` (z-depth, metres) and ``student`` ``(N, 32)``:
what the vehicle knows without a map (:data:`STATE_LAYOUT`). ``inputs`` picks the parts the MLP sees:
the paper's ``(velocity, rotation)`` (v, R(q)), optionally ``body_rates`` (gyro), ``last_action``
(the policy's own previous command) and ``next_target`` (the next waypoint or gate, else the goal, relative
to the vehicle: what a navigation stack gives a student that flies several cases of a world; a departure
from the paper's per-case students, docs/vision.md) and ``route`` (where a floor plan's guiding path runs: γ(t),
the path point and tangent, the progress; only with ``world.route_around=structure``, checked by the vision
pipeline, since a path planned around every obstacle would tell them). ``z``, v and omega are normalised with
statistics fitted once on teacher-flown frames (:meth:`StudentPolicy.fit_normaliser`); R(q) and the last
action enter as they are. The output lives in the teacher's action space (the env clamps it to [-1, 1]).

Students are registry entries (``STUDENTS``: ``mlp`` here, ``gru`` in :mod:`pafl.vision.recurrent`), built
from ``encoder, latent_dim, max_range`` and their YAML parameters. A recurrent one carries a hidden state
from step to step: :meth:`StudentPolicy.actor` gives the ``obs -> action`` callable that holds it and whose
``reset(done)`` zeroes it where an episode ended (a feed-forward student's actor has nothing to reset).

A student checkpoint (``model_<k>.pt`` in ``<run>/student/``) holds ``kind: pafl_student``, the
student's registry name and parameters, the encoder's registry spec, the image size and range and the
state dict, so that :func:`load_student` rebuilds it without the run's config.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import torch
import torch.nn as nn
from rsl_rl.modules import MLP
from tensordict import TensorDict

from pafl.checkpoints import load_checkpoint, save_atomic
from pafl.math3d import quat_to_matrix
from pafl.registry import STUDENTS
from pafl.sensors import attach_camera
from pafl.vision.autoencoder import build_encoder, depth_to_input, frozen_encoder

KIND = "pafl_student"
STATE_LAYOUT = {  # part of the "student" group -> (start, stop, normalised)
    "velocity": (0, 3, True),      # m/s, world frame
    "rotation": (3, 12, False),    # R(q) row-major
    "body_rates": (12, 15, True),  # rad/s, body frame
    "last_action": (15, 19, False),
    "next_target": (19, 22, True),  # m, world frame: next waypoint/gate (else the goal) minus the position
    "route": (22, 32, True),  # world frame: γ(t) - p, path point - p (m), tangent, progress fraction
}
STATE_DIM = 32
# the parts after v and R(q), in layout order: what preprocess takes as optional arguments (None: zeros)
OPTIONAL_PARTS = ("body_rates", "last_action", "next_target", "route")
PAPER_INPUTS = ("velocity", "rotation")


def state_columns(inputs: tuple[str, ...] | list[str]) -> list[int]:
    """Columns of the ``student`` group that ``inputs`` selects, in layout order."""
    unknown = set(inputs) - set(STATE_LAYOUT)
    if unknown or not inputs:
        raise ValueError(f"student inputs: unknown {sorted(unknown)} or none given; choose from {list(STATE_LAYOUT)}")
    return [c for k, (a, b, _) in STATE_LAYOUT.items() if k in inputs for c in range(a, b)]


@STUDENTS.register("none")
def no_student(encoder: nn.Module, latent_dim: int, max_range: float) -> None:
    """No vision student (``student=none``: runs that train or fly a teacher only)."""
    return None


@STUDENTS.register("mlp")
class StudentPolicy(nn.Module):
    """Student MLP on the frozen encoder's embedding and the chosen parts of the vehicle state.

    Args:
        encoder: ``(N, 1, H, W)`` in [0, 1] -> ``(N, latent_dim)``; frozen here.
        latent_dim: size of z.
        max_range: the camera's range, metres (input scaling, :func:`depth_to_input`).
        hidden_dims: MLP hidden widths. activation: their activation (rsl-rl names: elu, relu, ...).
        inputs: parts of :data:`STATE_LAYOUT` the MLP sees (default: the paper's v and R(q)).
    """

    name = "mlp"
    is_recurrent = False

    def __init__(self, encoder: nn.Module, latent_dim: int, max_range: float,
                 hidden_dims: tuple[int, ...] = (256, 256), activation: str = "elu",
                 inputs: tuple[str, ...] = PAPER_INPUTS) -> None:
        super().__init__()
        self.encoder = encoder.eval()
        for p in self.encoder.parameters():
            p.requires_grad_(False)
        self.latent_dim, self.max_range = int(latent_dim), float(max_range)
        self.hidden_dims, self.activation = [int(h) for h in hidden_dims], str(activation)
        cols = state_columns(inputs)
        self.inputs = [k for k in STATE_LAYOUT if k in inputs]
        self.register_buffer("z_mean", torch.zeros(self.latent_dim))
        self.register_buffer("z_std", torch.ones(self.latent_dim))
        self.register_buffer("s_mean", torch.zeros(STATE_DIM))
        self.register_buffer("s_std", torch.ones(STATE_DIM))
        self.register_buffer("columns", torch.tensor(cols, dtype=torch.long))
        self.feature_dim = self.latent_dim + len(cols)
        self.mlp = MLP(self._head_input_dim(), 4, self.hidden_dims, self.activation)

    def _head_input_dim(self) -> int:
        return self.feature_dim

    def spec(self) -> dict[str, Any]:
        """The registry parameters that rebuild this student (beside ``encoder, latent_dim, max_range``)."""
        return {"hidden_dims": list(self.hidden_dims), "activation": self.activation, "inputs": list(self.inputs)}

    def trainable(self) -> list[nn.Parameter]:
        """What distillation trains (everything but the frozen encoder)."""
        return [p for p in self.parameters() if p.requires_grad]

    def reset_head(self, seed: int) -> None:
        """Re-initialise the trainable layers (DAgger's refit from scratch), seeded."""
        frozen = {id(m) for m in self.encoder.modules()}
        with torch.random.fork_rng():
            torch.manual_seed(seed)
            for m in self.modules():
                if id(m) not in frozen and hasattr(m, "reset_parameters"):
                    m.reset_parameters()

    def actor(self) -> StudentActor:
        """``obs -> action`` for one env's vehicles, with ``reset(done)`` (a no-op here: no state)."""
        return StudentActor(self)

    def train(self, mode: bool = True) -> StudentPolicy:
        super().train(mode)
        self.encoder.eval()  # frozen, always
        return self

    @torch.no_grad()
    def fit_normaliser(self, z: torch.Tensor, state: torch.Tensor, min_std: float = 1e-3) -> None:
        """Set the statistics from ``(M, latent_dim)`` embeddings and ``(M, 32)`` states (only the
        parts marked normalised in :data:`STATE_LAYOUT` get them; the others keep mean 0, std 1)."""
        self.z_mean.copy_(z.mean(0))
        self.z_std.copy_(z.std(0).clamp(min=min_std))
        for a, b, normalised in STATE_LAYOUT.values():
            if normalised:
                self.s_mean[a:b] = state[:, a:b].mean(0)
                self.s_std[a:b] = state[:, a:b].std(0).clamp(min=min_std)

    def embed(self, x: torch.Tensor) -> torch.Tensor:
        """``(N, 1, H, W)`` inputs in [0, 1] -> raw ``(N, latent_dim)`` z (no gradient through the encoder)."""
        with torch.no_grad():
            return self.encoder(x)

    def features(self, z: torch.Tensor, state: torch.Tensor) -> torch.Tensor:
        """Raw z ``(N, latent_dim)`` and state ``(N, 32)`` -> the MLP's input."""
        zn = (z - self.z_mean) / self.z_std
        sn = ((state - self.s_mean) / self.s_std).index_select(1, self.columns)
        return torch.cat((zn, sn), dim=-1)

    def head(self, z: torch.Tensor, state: torch.Tensor) -> torch.Tensor:
        """Raw z ``(N, latent_dim)`` and state ``(N, 32)`` -> actions ``(N, 4)``."""
        return self.mlp(self.features(z, state))

    def forward(self, x: torch.Tensor, state: torch.Tensor) -> torch.Tensor:
        """Inputs in [0, 1] ``(N, 1, H, W)`` and state ``(N, 32)`` -> actions ``(N, 4)``."""
        return self.head(self.encoder(x), state)

    def act(self, obs: TensorDict) -> torch.Tensor:
        """The env's observation groups ``depth`` and ``student`` -> actions ``(N, 4)``."""
        return self(depth_to_input(obs["depth"], self.max_range), obs["student"])

    def sequence(self, z: torch.Tensor, state: torch.Tensor, starts: torch.Tensor,
                 h: torch.Tensor | None = None) -> tuple[torch.Tensor, torch.Tensor | None]:
        """Raw z ``(T, B, latent)``, state ``(T, B, 32)``, episode starts ``(T, B)`` -> actions ``(T, B, 4)``
        and the carried state (None here: a feed-forward student acts on each step alone)."""
        return self.head(z, state), None

    def preprocess(self, depth_m: torch.Tensor, vel: torch.Tensor, quat: torch.Tensor,
                   omega: torch.Tensor | None = None, last_action: torch.Tensor | None = None,
                   next_target: torch.Tensor | None = None,
                   route: torch.Tensor | None = None) -> tuple[torch.Tensor, torch.Tensor]:
        """One camera frame and vehicle state -> network inputs (the deployment pre-processing).

        Args:
            depth_m: ``(H, W)`` z-depth in metres. vel: ``(3,)`` m/s, world frame. quat: ``(4,)`` ``(w, x, y, z)``.
            omega: ``(3,)`` rad/s body rates (None: zeros). last_action: ``(4,)`` (None: zeros).
            next_target: ``(3,)`` m, the next waypoint/goal minus the position, world frame (None: zeros).
            route: ``(10,)``: γ(t) - p, path point - p, tangent (world frame), progress fraction (None: zeros).

        Returns:
            ``x (1, 1, H, W)`` in [0, 1] and ``state (1, 32)``.
        """
        x = depth_to_input(depth_m, self.max_range).view(1, 1, *depth_m.shape)
        parts = zip((omega, last_action, next_target, route), _widths())
        state = torch.cat((vel.view(1, 3), quat_to_matrix(quat.view(1, 4)).view(1, 9),
                           *(torch.zeros(1, k) if v is None else v.view(1, k) for v, k in parts)), dim=-1)
        return x, state


class StudentActor:
    """The callable that flies a student: ``obs -> (N, 4)`` actions, holding a recurrent student's hidden
    state ``(layers, N, hidden)`` between calls (zeros at the first call) and zeroing the rows of
    vehicles whose episode ended (:meth:`reset`). Callers that fly a policy through several episodes
    (``collect``, ``fly_case``) call ``reset(done)`` after each env step."""

    def __init__(self, student: StudentPolicy) -> None:
        self.student = student
        self.h: torch.Tensor | None = None

    def __call__(self, obs: TensorDict) -> torch.Tensor:
        x = depth_to_input(obs["depth"], self.student.max_range)
        if not self.student.is_recurrent:
            return self.student(x, obs["student"])
        n = x.shape[0]
        if self.h is None or self.h.shape[1] != n:
            self.h = self.student.initial_state(n, x.device)
        action, self.h = self.student(x, obs["student"], self.h)
        return action

    def reset(self, done: torch.Tensor | None = None) -> None:
        """Zero the hidden state of the vehicles where ``done`` ``(N,)`` is set (None: all)."""
        if self.h is None:
            return
        if done is None:
            self.h = None
        else:
            self.h = torch.where(done.bool().view(1, -1, 1), torch.zeros_like(self.h), self.h)


def preprocess_numpy(depth_m: np.ndarray, vel: np.ndarray, quat: np.ndarray, max_range: float,
                     omega: np.ndarray | None = None, last_action: np.ndarray | None = None,
                     next_target: np.ndarray | None = None,
                     route: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """:meth:`StudentPolicy.preprocess` in numpy (for exported policies run outside torch)."""
    x = np.nan_to_num(depth_m / np.float32(max_range), nan=1.0).clip(0.0, 1.0).astype(np.float32)
    w, qx, qy, qz = (float(v) for v in quat)
    rot = np.array([1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - w * qz), 2 * (qx * qz + w * qy),
                    2 * (qx * qy + w * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - w * qx),
                    2 * (qx * qz - w * qy), 2 * (qy * qz + w * qx), 1 - 2 * (qx * qx + qy * qy)], dtype=np.float32)
    parts = zip((omega, last_action, next_target, route), _widths())
    state = np.concatenate((np.asarray(vel, dtype=np.float32), rot,
                            *(np.zeros(k, np.float32) if v is None else np.asarray(v, np.float32).reshape(k)
                              for v, k in parts)))
    return x.reshape(1, 1, *depth_m.shape), state[None]


def _widths() -> list[int]:
    """The widths of :data:`OPTIONAL_PARTS` in the ``student`` group."""
    return [STATE_LAYOUT[k][1] - STATE_LAYOUT[k][0] for k in OPTIONAL_PARTS]


def build_student(name: str, encoder: nn.Module, latent_dim: int, max_range: float, **params: Any) -> StudentPolicy:
    """The registered student ``name`` (``STUDENTS``: ``mlp`` here, ``gru`` registered by the package,
    :mod:`pafl.vision`) around ``encoder``; ``params`` checked by signature."""
    if "inputs" in params:
        params["inputs"] = tuple(params["inputs"])
    return STUDENTS.build_section({"name": name, **params}, "student", encoder=encoder, latent_dim=int(latent_dim),
                                  max_range=float(max_range))


def new_student(autoencoder: nn.Module, max_range: float, hidden_dims=(256, 256), activation: str = "elu",
                inputs: tuple[str, ...] = PAPER_INPUTS, name: str = "mlp", **params: Any) -> StudentPolicy:
    """A student ``name`` around a frozen copy of ``autoencoder.encoder``."""
    return build_student(name, frozen_encoder(autoencoder), autoencoder.latent_dim, max_range,
                         hidden_dims=tuple(hidden_dims), activation=activation, inputs=tuple(inputs), **params)


def save_student(student: StudentPolicy, path: str | Path, encoder_spec: dict[str, Any], height: int, width: int,
                 info: dict[str, Any] | None = None) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    save_atomic({"kind": KIND, "student": student.name, "params": student.spec(), "encoder": dict(encoder_spec),
                "height": int(height), "width": int(width), "latent_dim": student.latent_dim,
                "max_range": student.max_range, "state_dict": student.state_dict(), "info": info or {}}, path)
    return path


def is_student_checkpoint(path: str | Path) -> bool:
    """Whether ``path`` is a :func:`save_student` checkpoint (a PPO checkpoint is not)."""
    try:
        ck = load_checkpoint(path, map_location="cpu")  # weights only: a file that needs code is refused
    except FileNotFoundError:
        return False
    return isinstance(ck, dict) and ck.get("kind") == KIND


def _with_full_state_stats(state_dict: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    """Students saved before ``next_target`` (19 numbers) or ``route`` (22) joined the state get the statistics of
    the missing parts as mean 0, std 1: they never select them, so their actions do not change."""
    out = dict(state_dict)
    for key, fill in (("s_mean", 0.0), ("s_std", 1.0)):
        v = out.get(key)
        if v is not None and v.numel() < STATE_DIM:
            out[key] = torch.cat((v, torch.full((STATE_DIM - v.numel(),), fill, dtype=v.dtype, device=v.device)))
    return out


def load_student(path: str | Path, device: str = "cpu") -> tuple[StudentPolicy, dict[str, Any]]:
    """A saved student (eval mode) and its checkpoint dict (without the weights)."""
    ck = load_checkpoint(path, map_location=device)
    if not (isinstance(ck, dict) and ck.get("kind") == KIND):
        raise ValueError(f"{path} is not a pafl student checkpoint (kind '{KIND}')")
    ae = build_encoder(ck["encoder"], ck["height"], ck["width"])
    params = ck.get("params") or {k: ck[k] for k in ("hidden_dims", "activation", "inputs")}  # older: MLP keys
    student = build_student(ck.get("student", "mlp"), ae.encoder, ck["latent_dim"], ck["max_range"], **params)
    student.load_state_dict(_with_full_state_stats(ck["state_dict"]))
    meta = {k: v for k, v in ck.items() if k != "state_dict"}
    return student.to(device).eval(), meta


def student_policy_loader(cfg: dict[str, Any], checkpoint: str | Path, env):
    """``evaluate``'s policy loader for students: attaches the configured camera to ``env`` (if it has none)
    and returns its :meth:`~StudentPolicy.actor` (``obs -> action``, ``reset(done)``). Fails when the camera does
    not match the one the student learnt on."""

    student, meta = load_student(checkpoint, str(cfg["device"]))
    cam = attach_camera(env, cfg)
    shape, rng = (int(cam.cam.height), int(cam.cam.width)), float(cam.cam.max_range)
    if shape != (meta["height"], meta["width"]) or abs(rng - meta["max_range"]) > 1e-6:
        raise ValueError(f"student {checkpoint} learnt on {meta['height']}x{meta['width']} images, range "
                         f"{meta['max_range']} m; the configured camera gives {shape[0]}x{shape[1]}, {rng} m")
    return student.actor()
