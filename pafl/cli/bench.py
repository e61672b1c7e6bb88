"""``pafl-bench``: throughput figures as JSON lines ``{"metric", "value", "unit", ...}``.

Each benchmark is a registered function (``pafl.registry.BENCHMARKS``) that prints its own lines
with :func:`pafl.bench.emit`; ``pafl-bench`` runs all of them, or those named with ``--only``.
Figures are medians of ``--repeats`` timed blocks after a warm-up (this machine is shared and noisy).
"""

from __future__ import annotations

import argparse

import pafl.components  # noqa: F401  (registers the built-in benchmarks: env, train, depth, layouts, ...)
from pafl.bench import BenchArgs
from pafl.cli.common import compose
from pafl.registry import BENCHMARKS, load_plugins
from pafl.scaling_bench import OPT_IN  # also registers `launcher` and `device`


def main(argv: list[str] | None = None) -> None:
    load_plugins()  # a plugin's benchmarks beside the built-ins
    ap = argparse.ArgumentParser(prog="pafl-bench", description="pafl throughput benchmarks (JSON lines)")
    ap.add_argument("--num-envs", type=int, default=4096)
    ap.add_argument("--steps", type=int, default=50, help="steps per timed block")
    ap.add_argument("--repeats", type=int, default=5, help="timed blocks; the median is reported")
    ap.add_argument("--world", default="columns")
    ap.add_argument("--experiment", default=None, help="experiment whose settings `train` times (columns_teacher)")
    ap.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE",
                    help="Hydra overrides for `train` on top of --experiment (e.g. algo.num_learning_epochs=3), "
                         "and for `env` (e.g. +dynamics.kernel=numba)")
    ap.add_argument("--device", default="cpu", help="`device`: cpu or cuda (docs/scaling.md)")
    ap.add_argument("--only", nargs="*", default=None,
                    help=f"benchmarks to run (of: {', '.join(BENCHMARKS.names())}; "
                         f"{', '.join(OPT_IN)} only when named)")
    args = ap.parse_args(argv)
    bargs = BenchArgs(args.num_envs, args.steps, args.repeats, args.world, args.experiment, tuple(args.set),
                      args.device, compose=compose)
    for name in args.only or [n for n in BENCHMARKS.names() if n not in OPT_IN]:
        BENCHMARKS.get(name)(bargs)


if __name__ == "__main__":
    main()
