"""``pafl-vision experiment=<name> [overrides]``: the vision pipeline, teacher checkpoint to evaluated student.

``pafl-vision recipe=<family>/<row> [overrides]``: a student's recipe (``command: pafl-vision``), into
``runs/recipe/<family>/<row>/<stage>`` (the recipe runner of ``pafl-train``).

Collects teacher-flown depth frames, trains the autoencoder, distils the student (``distill=bc|dagger|
rsl_distillation``) and evaluates teacher and student; the run dir is Hydra's (``runs/<run_name>/<time>``).
"""

from __future__ import annotations

import sys
from typing import Any

from pafl.cli.common import hydra_main


def _vision(cfg: dict[str, Any], run_dir: str) -> None:
    from pafl.vision.pipeline import run_pipeline

    results = run_pipeline(cfg, run_dir)
    print(open(f"{run_dir}/table.md").read())
    for b in results["bar"]:
        ratio = b["time_ratio_minus_1"]
        dt = "n/a" if ratio is None else f"{100 * ratio:+.1f} %"
        print(f"pafl-vision: {b['world']} case {b['case']}: student success {100 * b['student_success']:.0f} %, "
              f"mean flight time vs teacher {dt}; bar {'met' if b['met'] else 'not met'}")
    print(f"pafl-vision: done in {results['timings_s']['total_s']:.0f} s; results in {run_dir}/results.json, "
          f"student in {run_dir}/student")


_vision_main = hydra_main("pafl-vision", _vision)


def main() -> None:
    if any(a.startswith("recipe=") for a in sys.argv[1:]):
        from pafl.cli.recipe import main as recipe_main

        recipe_main(sys.argv[1:], prog="pafl-vision")
    else:
        _vision_main()


if __name__ == "__main__":
    main()
