"""The vision student as an rsl-rl model, for rsl-rl's ``DistillationRunner``.

rsl-rl builds it as ``RslVisionStudent(obs, obs_groups, "student", 4, **cfg)`` from the runner config's
``student`` entry (``class_name: "pafl.vision.rsl_student:RslVisionStudent"``). ``init_checkpoint`` is
a :func:`~pafl.vision.student.save_student` file: its frozen encoder, its z/v normaliser and its MLP
(shape and weights, so a behaviour-cloned start carries over) become this model's. The obs set
``student`` must list the groups ``depth`` and ``student``; :meth:`to_student` turns the trained model
back into a :class:`~pafl.vision.student.StudentPolicy`. :class:`RslRecurrentVisionStudent` is the same for a
recurrent student (``student: gru``): an ``RNNModel`` whose GRU runs on the student's features, its hidden
state reset by rsl-rl on ``done`` and carried through the runner's updates.
"""

from __future__ import annotations

import copy

import torch
from rsl_rl.models import MLPModel, RNNModel
from tensordict import TensorDict

from pafl.vision.autoencoder import depth_to_input
from pafl.vision.student import STATE_DIM, StudentPolicy, load_student

GROUPS = ("depth", "student")


class FrozenEncoder:
    """Mixin of the rsl-rl student models: ``train()`` leaves the frozen encoder in eval mode."""

    def train(self, mode: bool = True):
        super().train(mode)
        self.core.encoder.eval()
        return self


class RslVisionStudent(FrozenEncoder, MLPModel):
    """``MLPModel`` whose latent is the student's features (normalised z ⊕ its chosen state parts).

    Args:
        obs, obs_groups, obs_set, output_dim: as rsl-rl passes them.
        init_checkpoint: a saved student (encoder, normaliser, MLP shape and initial weights).
        distribution_cfg: rsl-rl's output distribution (the student acts stochastically while collecting).
    """

    def __init__(self, obs: TensorDict, obs_groups: dict[str, list[str]], obs_set: str, output_dim: int,
                 init_checkpoint: str, distribution_cfg: dict | None = None) -> None:
        core, _ = load_student(init_checkpoint)
        self._in_dim = core.mlp[0].in_features  # a plain int: allowed before nn.Module.__init__
        super().__init__(obs, obs_groups, obs_set, output_dim, hidden_dims=core.hidden_dims,
                         activation=core.activation, obs_normalization=False, distribution_cfg=distribution_cfg)
        self.mlp.load_state_dict(core.mlp.state_dict())
        core.mlp = torch.nn.Identity()  # the MLP lives in self.mlp (trained by rsl-rl)
        self.core = core

    def _get_obs_dim(self, obs: TensorDict, obs_groups: dict[str, list[str]], obs_set: str) -> tuple[list[str], int]:
        groups = list(obs_groups[obs_set])
        if sorted(groups) != sorted(GROUPS):
            raise ValueError(f"RslVisionStudent: obs set '{obs_set}' must be the groups {list(GROUPS)}, got {groups}")
        if obs["depth"].dim() != 4 or obs["student"].shape[-1] != STATE_DIM:
            raise ValueError(f"RslVisionStudent: need depth (N, 1, H, W) and student (N, {STATE_DIM}); got "
                             f"{tuple(obs['depth'].shape)} and {tuple(obs['student'].shape)}")
        return list(GROUPS), self._in_dim

    def _get_latent_dim(self) -> int:
        return self._in_dim

    def get_latent(self, obs: TensorDict, masks: torch.Tensor | None = None, hidden_state=None) -> torch.Tensor:
        z = self.core.embed(depth_to_input(obs["depth"], self.core.max_range))
        return self.core.features(z, obs["student"])

    def to_student(self) -> StudentPolicy:
        """A :class:`StudentPolicy` with this model's encoder, normaliser and (deterministic) MLP."""
        student = copy.deepcopy(self.core)
        student.mlp = copy.deepcopy(self.mlp)
        return student.eval()


class RslRecurrentVisionStudent(FrozenEncoder, RNNModel):
    """``RNNModel`` whose GRU input is a recurrent student's features; its GRU and MLP head start as the
    saved student's.

    Args:
        obs, obs_groups, obs_set, output_dim: as rsl-rl passes them.
        init_checkpoint: a saved recurrent student (``student: gru``).
        distribution_cfg: rsl-rl's output distribution.
    """

    def __init__(self, obs: TensorDict, obs_groups: dict[str, list[str]], obs_set: str, output_dim: int,
                 init_checkpoint: str, distribution_cfg: dict | None = None) -> None:
        core, _ = load_student(init_checkpoint)
        if not core.is_recurrent:
            raise ValueError(f"RslRecurrentVisionStudent: {init_checkpoint} is a feed-forward student; "
                             "use RslVisionStudent")
        self._in_dim = core.feature_dim  # a plain int: allowed before nn.Module.__init__
        super().__init__(obs, obs_groups, obs_set, output_dim, hidden_dims=core.hidden_dims,
                         activation=core.activation, obs_normalization=False, distribution_cfg=distribution_cfg,
                         rnn_type="gru", rnn_hidden_dim=core.rnn_hidden_dim, rnn_num_layers=core.rnn_num_layers)
        self.rnn.rnn.load_state_dict(core.rnn.state_dict())
        self.mlp.load_state_dict(core.mlp.state_dict())
        core.rnn, core.mlp = torch.nn.Identity(), torch.nn.Identity()  # trained here, as self.rnn and self.mlp
        self.core = core

    _get_obs_dim = RslVisionStudent._get_obs_dim

    def get_latent(self, obs: TensorDict, masks: torch.Tensor | None = None, hidden_state=None) -> torch.Tensor:
        z = self.core.embed(depth_to_input(obs["depth"], self.core.max_range))
        return self.rnn(self.core.features(z, obs["student"]), masks, hidden_state).squeeze(0)

    def to_student(self) -> StudentPolicy:
        """The recurrent :class:`StudentPolicy` with this model's encoder, normaliser, GRU and MLP."""
        student = copy.deepcopy(self.core)
        student.rnn = copy.deepcopy(self.rnn.rnn)
        student.mlp = copy.deepcopy(self.mlp)
        return student.eval()
