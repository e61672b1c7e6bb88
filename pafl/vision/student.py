"""The vision student: frozen encoder -> normalised z ⊕ vehicle state -> MLP -> the teacher's 4 actions.

Inputs are the env's groups ``depth`` ``(N, 1, H, W)`` (z-depth, metres) and ``student`` ``(N, 19)``:
what the vehicle knows without a map (:data:`STATE_LAYOUT`). ``inputs`` picks the parts the MLP sees:
the paper's ``(velocity, rotation)`` (v, R(q)), optionally ``body_rates`` (gyro) and ``last_action``
(the policy's own previous command). ``z``, v and omega are normalised with statistics fitted once on
teacher-flown frames (:meth:`StudentPolicy.fit_normaliser`); R(q) and the last action enter as they are.
The output lives in the teacher's action space (the env clamps it to [-1, 1]).

A student checkpoint (``model_<k>.pt`` in ``<run>/student/``) holds ``kind: pafl_student``, the
encoder's registry spec, the image size and range, the MLP's shape and inputs and the state dict, so
that :func:`load_student` rebuilds it without the run's config.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import torch
import torch.nn as nn
from rsl_rl.modules import MLP
from tensordict import TensorDict

from pafl.math3d import quat_to_matrix
from pafl.vision.autoencoder import build_encoder, depth_to_input, frozen_encoder

KIND = "pafl_student"
STATE_LAYOUT = {  # part of the "student" group -> (start, stop, normalised)
    "velocity": (0, 3, True),      # m/s, world frame
    "rotation": (3, 12, False),    # R(q) row-major
    "body_rates": (12, 15, True),  # rad/s, body frame
    "last_action": (15, 19, False),
}
STATE_DIM = 19
PAPER_INPUTS = ("velocity", "rotation")


def state_columns(inputs: tuple[str, ...] | list[str]) -> list[int]:
    """Columns of the ``student`` group that ``inputs`` selects, in layout order."""
    unknown = set(inputs) - set(STATE_LAYOUT)
    if unknown or not inputs:
        raise ValueError(f"student inputs: unknown {sorted(unknown)} or none given; choose from {list(STATE_LAYOUT)}")
    return [c for k, (a, b, _) in STATE_LAYOUT.items() if k in inputs for c in range(a, b)]


class StudentPolicy(nn.Module):
    """Student MLP on the frozen encoder's embedding and the chosen parts of the vehicle state.

    Args:
        encoder: ``(N, 1, H, W)`` in [0, 1] -> ``(N, latent_dim)``; frozen here.
        latent_dim: size of z.
        max_range: the camera's range, metres (input scaling, :func:`depth_to_input`).
        hidden_dims: MLP hidden widths. activation: their activation (rsl-rl names: elu, relu, ...).
        inputs: parts of :data:`STATE_LAYOUT` the MLP sees (default: the paper's v and R(q)).
    """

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
        self.mlp = MLP(self.latent_dim + len(cols), 4, self.hidden_dims, self.activation)

    def train(self, mode: bool = True) -> StudentPolicy:
        super().train(mode)
        self.encoder.eval()  # frozen, always
        return self

    @torch.no_grad()
    def fit_normaliser(self, z: torch.Tensor, state: torch.Tensor, min_std: float = 1e-3) -> None:
        """Set the statistics from ``(M, latent_dim)`` embeddings and ``(M, 19)`` states (only the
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
        """Raw z ``(N, latent_dim)`` and state ``(N, 19)`` -> the MLP's input."""
        zn = (z - self.z_mean) / self.z_std
        sn = ((state - self.s_mean) / self.s_std).index_select(1, self.columns)
        return torch.cat((zn, sn), dim=-1)

    def head(self, z: torch.Tensor, state: torch.Tensor) -> torch.Tensor:
        """Raw z ``(N, latent_dim)`` and state ``(N, 19)`` -> actions ``(N, 4)``."""
        return self.mlp(self.features(z, state))

    def forward(self, x: torch.Tensor, state: torch.Tensor) -> torch.Tensor:
        """Inputs in [0, 1] ``(N, 1, H, W)`` and state ``(N, 19)`` -> actions ``(N, 4)``."""
        return self.head(self.encoder(x), state)

    def act(self, obs: TensorDict) -> torch.Tensor:
        """The env's observation groups ``depth`` and ``student`` -> actions ``(N, 4)``."""
        return self(depth_to_input(obs["depth"], self.max_range), obs["student"])

    def preprocess(self, depth_m: torch.Tensor, vel: torch.Tensor, quat: torch.Tensor,
                   omega: torch.Tensor | None = None, last_action: torch.Tensor | None = None
                   ) -> tuple[torch.Tensor, torch.Tensor]:
        """One camera frame and vehicle state -> network inputs (the deployment pre-processing).

        Args:
            depth_m: ``(H, W)`` z-depth in metres. vel: ``(3,)`` m/s, world frame. quat: ``(4,)`` ``(w, x, y, z)``.
            omega: ``(3,)`` rad/s body rates (None: zeros). last_action: ``(4,)`` (None: zeros).

        Returns:
            ``x (1, 1, H, W)`` in [0, 1] and ``state (1, 19)``.
        """
        x = depth_to_input(depth_m, self.max_range).view(1, 1, *depth_m.shape)
        omega = torch.zeros(3) if omega is None else omega
        last_action = torch.zeros(4) if last_action is None else last_action
        state = torch.cat((vel.view(1, 3), quat_to_matrix(quat.view(1, 4)).view(1, 9), omega.view(1, 3),
                           last_action.view(1, 4)), dim=-1)
        return x, state


def preprocess_numpy(depth_m: np.ndarray, vel: np.ndarray, quat: np.ndarray, max_range: float,
                     omega: np.ndarray | None = None, last_action: np.ndarray | None = None
                     ) -> tuple[np.ndarray, np.ndarray]:
    """:meth:`StudentPolicy.preprocess` in numpy (for exported policies run outside torch)."""
    x = np.nan_to_num(depth_m / np.float32(max_range), nan=1.0).clip(0.0, 1.0).astype(np.float32)
    w, qx, qy, qz = (float(v) for v in quat)
    rot = np.array([1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - w * qz), 2 * (qx * qz + w * qy),
                    2 * (qx * qy + w * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - w * qx),
                    2 * (qx * qz - w * qy), 2 * (qy * qz + w * qx), 1 - 2 * (qx * qx + qy * qy)], dtype=np.float32)
    state = np.concatenate((np.asarray(vel, dtype=np.float32), rot,
                            np.zeros(3, np.float32) if omega is None else np.asarray(omega, dtype=np.float32),
                            np.zeros(4, np.float32) if last_action is None else np.asarray(last_action, np.float32)))
    return x.reshape(1, 1, *depth_m.shape), state[None]


def new_student(autoencoder: nn.Module, max_range: float, hidden_dims, activation: str,
                inputs: tuple[str, ...] = PAPER_INPUTS) -> StudentPolicy:
    """A student around a frozen copy of ``autoencoder.encoder``."""
    return StudentPolicy(frozen_encoder(autoencoder), autoencoder.latent_dim, max_range, hidden_dims, activation,
                         tuple(inputs))


def save_student(student: StudentPolicy, path: str | Path, encoder_spec: dict[str, Any], height: int, width: int,
                 info: dict[str, Any] | None = None) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    torch.save({"kind": KIND, "encoder": dict(encoder_spec), "height": int(height), "width": int(width),
                "latent_dim": student.latent_dim, "max_range": student.max_range,
                "hidden_dims": student.hidden_dims, "activation": student.activation, "inputs": student.inputs,
                "state_dict": student.state_dict(), "info": info or {}}, path)
    return path


def is_student_checkpoint(path: str | Path) -> bool:
    """Whether ``path`` is a :func:`save_student` checkpoint (a PPO checkpoint is not)."""
    try:
        ck = torch.load(str(path), map_location="cpu", weights_only=False)
    except Exception:
        return False
    return isinstance(ck, dict) and ck.get("kind") == KIND


def load_student(path: str | Path, device: str = "cpu") -> tuple[StudentPolicy, dict[str, Any]]:
    """A saved student (eval mode) and its checkpoint dict (without the weights)."""
    ck = torch.load(str(path), map_location=device, weights_only=False)
    if not (isinstance(ck, dict) and ck.get("kind") == KIND):
        raise ValueError(f"{path} is not a pafl student checkpoint (kind '{KIND}')")
    ae = build_encoder(ck["encoder"], ck["height"], ck["width"])
    student = StudentPolicy(ae.encoder, ck["latent_dim"], ck["max_range"], ck["hidden_dims"], ck["activation"],
                            tuple(ck["inputs"]))
    student.load_state_dict(ck["state_dict"])
    meta = {k: v for k, v in ck.items() if k != "state_dict"}
    return student.to(device).eval(), meta


def student_policy_loader(cfg: dict[str, Any], checkpoint: str | Path, env):
    """``evaluate``'s policy loader for students: attaches the configured camera to ``env`` (if it has none)
    and returns ``obs -> action``. Fails when the camera does not match the one the student learnt on."""
    from pafl.vision.data import attach_camera

    student, meta = load_student(checkpoint, str(cfg.get("device", "cpu")))
    cam = attach_camera(env, cfg)
    shape, rng = (int(cam.cam.height), int(cam.cam.width)), float(cam.cam.max_range)
    if shape != (meta["height"], meta["width"]) or abs(rng - meta["max_range"]) > 1e-6:
        raise ValueError(f"student {checkpoint} learnt on {meta['height']}x{meta['width']} images, range "
                         f"{meta['max_range']} m; the configured camera gives {shape[0]}x{shape[1]}, {rng} m")
    return student.act
