"""Stopping a training run on SIGINT or SIGTERM at the next iteration boundary, so that it can save first.

Inside :class:`StopOnSignal`, the first SIGINT or SIGTERM only sets a flag; :meth:`StopOnSignal.check`, called
by the runner after each iteration, then raises :class:`StopRequested`. Nothing is cut in the middle of a
rollout or an update, so the checkpoint saved then is the state after a whole iteration. A second signal
stops at once (``KeyboardInterrupt``), for a run that must end now.
"""

from __future__ import annotations

import signal
import threading
from types import FrameType

SIGNALS = (signal.SIGINT, signal.SIGTERM)


class StopRequested(Exception):
    """Raised at an iteration boundary after a signal; carries the signal's number."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


class TrainingInterrupted(Exception):
    """A run stopped by a signal after saving; the CLI turns it into one line and exit code 128 + signum."""

    def __init__(self, signum: int, checkpoint: str | None, iteration: int) -> None:
        name = signal.Signals(signum).name
        where = f"saved {checkpoint} (iteration {iteration})" if checkpoint else "nothing to save"
        super().__init__(f"{name} received: stopped after iteration {iteration}, {where}, logger closed; "
                         f"go on with train.resume=<run dir>")
        self.signum, self.checkpoint, self.iteration = signum, checkpoint, iteration


class StopOnSignal:
    """Context manager: SIGINT/SIGTERM set :attr:`signum` (a second one raises KeyboardInterrupt at once).

    Outside the main thread signals cannot be caught; there it does nothing.
    """

    def __init__(self) -> None:
        self.signum: int | None = None
        self._previous: dict[int, object] = {}

    def __enter__(self) -> StopOnSignal:
        if threading.current_thread() is threading.main_thread():
            self._previous = {s: signal.signal(s, self._handle) for s in SIGNALS}
        return self

    def __exit__(self, *exc) -> None:
        for s, h in self._previous.items():
            signal.signal(s, h)
        self._previous = {}

    def _handle(self, signum: int, frame: FrameType | None) -> None:
        if self.signum is not None:
            raise KeyboardInterrupt(f"second {signal.Signals(signum).name}: stopped at once, without saving")
        self.signum = signum

    def check(self) -> None:
        """Raise :class:`StopRequested` if a signal came since :meth:`__enter__`."""
        if self.signum is not None:
            raise StopRequested(self.signum)
