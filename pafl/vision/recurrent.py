"""The recurrent vision student (registry ``STUDENTS``: ``gru``), the paper's stated future work.

Same inputs as the MLP student (normalised z ⊕ the chosen state parts, :class:`~pafl.vision.student.StudentPolicy`),
then a GRU that carries a hidden state ``h`` ``(layers, N, rnn_hidden_dim)`` from control step to control
step, then an MLP head to the teacher's 4 actions::

    features_t -> GRU(h_{t-1}) -> h_t -> MLP -> a_t

``h`` is zero at an episode's first step. The module's ``forward(x, state, h) -> (action, h_next)`` takes
and returns the hidden state explicitly, which is what TorchScript and ONNX export (``pafl-latency``):
the exported graph has inputs ``depth, state, h`` and outputs ``action, h_out``. Flying it in an env goes
through :meth:`~pafl.vision.student.StudentPolicy.actor`, which holds ``h`` and zeroes it where ``done``.

Training (``fit_student`` in :mod:`pafl.vision.distill`) runs truncated back-propagation through time over
each stored collection's per-vehicle streams in windows of ``train_window`` steps, carrying the
(detached) hidden state from window to window and zeroing it where an episode starts, as in flight.
"""

from __future__ import annotations

import torch
import torch.nn as nn

from pafl.registry import STUDENTS
from pafl.vision.student import PAPER_INPUTS, StudentPolicy


@STUDENTS.register("gru")
class RecurrentStudentPolicy(StudentPolicy):
    """GRU student on the frozen encoder's embedding and the chosen parts of the vehicle state.

    Args:
        encoder, latent_dim, max_range, activation, inputs: as :class:`StudentPolicy`.
        hidden_dims: the MLP head's hidden widths (after the GRU).
        rnn_hidden_dim: size of the GRU's hidden state.
        rnn_num_layers: stacked GRU layers.
        train_window: steps per truncated-BPTT window while distilling.
    """

    name = "gru"
    is_recurrent = True

    def __init__(self, encoder: nn.Module, latent_dim: int, max_range: float, hidden_dims: tuple[int, ...] = (128,),
                 activation: str = "elu", inputs: tuple[str, ...] = PAPER_INPUTS, rnn_hidden_dim: int = 64,
                 rnn_num_layers: int = 1, train_window: int = 32) -> None:
        if rnn_hidden_dim < 1 or rnn_num_layers < 1 or train_window < 1:
            raise ValueError(f"student gru: rnn_hidden_dim, rnn_num_layers and train_window must be >= 1 "
                             f"(got {rnn_hidden_dim}, {rnn_num_layers}, {train_window})")
        self.rnn_hidden_dim, self.rnn_num_layers = int(rnn_hidden_dim), int(rnn_num_layers)  # plain ints
        self.train_window = int(train_window)
        super().__init__(encoder, latent_dim, max_range, hidden_dims, activation, inputs)
        self.rnn = nn.GRU(self.feature_dim, self.rnn_hidden_dim, self.rnn_num_layers)

    def _head_input_dim(self) -> int:
        return self.rnn_hidden_dim

    def spec(self) -> dict:
        return {**super().spec(), "rnn_hidden_dim": self.rnn_hidden_dim, "rnn_num_layers": self.rnn_num_layers,
                "train_window": self.train_window}

    def initial_state(self, n: int, device: torch.device | str = "cpu") -> torch.Tensor:
        """Zeros ``(layers, n, rnn_hidden_dim)``: the state at an episode's first step."""
        return torch.zeros(self.rnn_num_layers, n, self.rnn_hidden_dim, device=device)

    def step(self, z: torch.Tensor, state: torch.Tensor, h: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Raw z ``(N, latent)``, state ``(N, 32)``, hidden ``(layers, N, H)`` -> actions ``(N, 4)``, next hidden."""
        out, h_next = self.rnn(self.features(z, state).unsqueeze(0), h)
        return self.mlp(out.squeeze(0)), h_next

    def head(self, z: torch.Tensor, state: torch.Tensor) -> torch.Tensor:
        raise TypeError("student gru: a recurrent student needs its hidden state; use step(z, state, h), "
                        "sequence(...) or actor()")

    def forward(self, x: torch.Tensor, state: torch.Tensor, h: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Inputs in [0, 1] ``(N, 1, H, W)``, state ``(N, 32)``, hidden ``(layers, N, H)`` -> ``(action, h_next)``."""
        return self.step(self.encoder(x), state, h)

    def act(self, obs) -> torch.Tensor:
        raise TypeError("student gru: a recurrent student keeps a hidden state between steps; fly student.actor()")

    def sequence(self, z: torch.Tensor, state: torch.Tensor, starts: torch.Tensor,
                 h: torch.Tensor | None = None) -> tuple[torch.Tensor, torch.Tensor]:
        """Raw z ``(T, B, latent)``, state ``(T, B, 32)``, episode starts ``(T, B)`` (bool), hidden ``(layers, B, H)``
        (None: zeros) -> actions ``(T, B, 4)`` and the hidden state after the last step. The hidden state is
        zeroed before each step flagged in ``starts``."""
        t_len, b = starts.shape
        h = self.initial_state(b, z.device) if h is None else h
        feats = self.features(z.reshape(t_len * b, -1), state.reshape(t_len * b, -1)).view(t_len, b, -1)
        keep = (~starts.bool()).to(feats.dtype).view(t_len, 1, b, 1)
        # one GRU call per stretch of steps without an episode start (where h must be zeroed)
        cuts = [0, *[t for t in starts.any(dim=1).nonzero().flatten().tolist() if t > 0], t_len]
        outs = []
        for a, e in zip(cuts[:-1], cuts[1:]):
            out, h = self.rnn(feats[a:e], h * keep[a])
            outs.append(out)
        return self.mlp(torch.cat(outs)), h
