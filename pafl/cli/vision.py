"""``pafl-vision experiment=<name> [overrides]``: the vision pipeline, teacher checkpoint to evaluated student.

Collects teacher-flown depth frames, trains the autoencoder, distils the student (``distill=bc|dagger|
rsl_distillation``) and evaluates teacher and student; the run dir is Hydra's (``runs/<run_name>/<time>``).
"""

from __future__ import annotations

import sys

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from pafl.cli.common import config_dir, to_plain


def _main(cfg: DictConfig) -> None:
    from pafl.vision.pipeline import run_pipeline

    run_dir = HydraConfig.get().runtime.output_dir
    try:
        results = run_pipeline(to_plain(cfg), run_dir)
    except (KeyError, ValueError, FileNotFoundError, RuntimeError) as e:
        print(f"pafl-vision: error: {e}", file=sys.stderr)
        raise SystemExit(2) from None
    print(open(f"{run_dir}/table.md").read())
    for b in results["bar"]:
        ratio = b["time_ratio_minus_1"]
        dt = "n/a" if ratio is None else f"{100 * ratio:+.1f} %"
        print(f"pafl-vision: {b['world']} case {b['case']}: student success {100 * b['student_success']:.0f} %, "
              f"mean flight time vs teacher {dt}; bar {'met' if b['met'] else 'not met'}")
    print(f"pafl-vision: done in {results['timings_s']['total_s']:.0f} s; results in {run_dir}/results.json, "
          f"student in {run_dir}/student")


def main() -> None:
    hydra.main(config_path=config_dir(), config_name="config", version_base="1.3")(_main)()


if __name__ == "__main__":
    main()
