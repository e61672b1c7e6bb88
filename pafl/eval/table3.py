"""Table III with statistics: PA vs k_pa = 0 students over several distillation seeds, on any Table I world.

For each world, teacher row (``state_nonpa``: k_pa = 0, ``teacher_pa``: PA; the shipped teachers of
``assets/table1.yaml``) and distillation seed, one ``pafl-vision`` run distils a student from that teacher and
evaluates teacher and student on the same starts (``<out>/<world>/<row>_s<seed>/eval/{teacher,student}``).
Runs already complete (with the asked number of evaluation runs) are kept, so a stopped study resumes.
:func:`aggregate` turns them into one row per world, case and policy: the mean success over seeds with a
t interval over seeds, the Wilson interval of the pooled flights, each seed's rate, flight time and yaw error.

On a drawn family (``forest``, ``rooms``: the teachers of its ``kind: generalise`` manifests) the question is asked
where it can be answered, on layouts no policy has seen: each student distils as its recipe says
(``configs/recipe/<family>/student_<row>.yaml``), then it and its teacher fly every case of the family's test
layouts (``world.splits.test``) ``runs`` times, one pooled "case" (``test``) per policy
(:func:`fly_test_layouts`). Beside PA and k_pa = 0, the hard-wired yaw row (``teacher_yaw``: yaw set to the
direction of flight, ``env.action=yaw_to_velocity``) where its teacher is shipped.
"""

from __future__ import annotations

import json
import math
import os
import re
import shutil
import subprocess
import sys
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pafl.eval.stats import difference_interval, t_interval, wilson_interval

# the student experiment per world (each distils from a student.teacher given on the command line)
STUDENT_EXPERIMENTS = {"columns": "columns_student_all", "office": "office_student_all",
                       "racing": "racing_student_all", "racing_mw": "racing_mw_student"}
TEACHER_ROWS = ("state_nonpa", "teacher_pa")
# drawn families (assets/generalise.yaml): their students distil by the recipe configs/recipe/<family>/<student>.yaml
DRAWN_FAMILIES = ("forest", "rooms")
# the hard-wired yaw baseline's teacher, and the three teachers on guiding paths planned around the walls only
# (world.route_around=structure), whose students are also told that route (student input ``route``), where shipped
ROUTE_ROWS = ("state_nonpa_route", "teacher_route", "teacher_yaw_route")
DRAWN_ROWS = (*TEACHER_ROWS, "teacher_yaw", *ROUTE_ROWS)
STUDENT_OF = {"state_nonpa": "student_nonpa", "teacher_pa": "student_pa", "teacher_yaw": "student_yaw",
              "state_nonpa_route": "student_nonpa_route", "teacher_route": "student_route",
              "teacher_yaw_route": "student_yaw_route"}
PAPER_NAMES = {"state_nonpa": "non-PA state (teacher)", "student_nonpa": "non-PA vision (student)",
               "teacher_pa": "PA state (teacher)", "student_pa": "PA vision (student)",
               "teacher_yaw": "hard-wired yaw state (teacher)", "student_yaw": "hard-wired yaw vision (student)",
               "state_nonpa_route": "non-PA state, route (teacher)",
               "student_nonpa_route": "non-PA vision, route (student)",
               "teacher_route": "PA state, route (teacher)", "student_route": "PA vision, route (student)",
               "teacher_yaw_route": "hard-wired yaw state, route (teacher)",
               "student_yaw_route": "hard-wired yaw vision, route (student)"}
POLICY_ORDER = ("state_nonpa", "student_nonpa", "teacher_pa", "student_pa", "teacher_yaw", "student_yaw",
                "state_nonpa_route", "student_nonpa_route", "teacher_route", "student_route",
                "teacher_yaw_route", "student_yaw_route")
ROUTE_STUDENTS = tuple(STUDENT_OF[r] for r in ROUTE_ROWS)
# each PA student and the students it is set against in world_summary: (its k_pa = 0 one, its hard-wired yaw one)
COMPARISONS = {"student_pa": ("student_nonpa", "student_yaw"),
               "student_route": ("student_nonpa_route", "student_yaw_route")}


@dataclass(frozen=True)
class Job:
    """One distillation: ``world``'s ``row`` teacher (its checkpoint), seed, run dir; ``variant`` names a
    setting of the study (e.g. a camera, :mod:`pafl.eval.camera_study`) given by ``overrides`` of pafl-vision."""

    world: str
    row: str
    seed: int
    teacher: Path
    run_dir: Path
    variant: str = ""
    overrides: tuple[str, ...] = ()

    def distilled(self) -> bool:
        """Whether the run's pipeline finished (its student and ``results.json`` written)."""
        return (self.run_dir / "results.json").is_file() and any((self.run_dir / "student").glob("model_*.pt"))

    def done(self, runs: int) -> bool:
        """Whether the run's student and teacher evaluations exist with ``runs`` flights per case."""
        for who in ("teacher", "student"):
            f = self.run_dir / "eval" / who / "results.json"
            if not f.is_file():
                return False
            cases = json.loads(f.read_text())["cases"]
            if not cases or any(int(c["runs"]) != runs for c in cases):
                return False
        return True


def plan_jobs(manifest: dict[str, dict[str, Path]], worlds: Iterable[str], seeds: Iterable[int],
              out: Path, rows: Iterable[str] = TEACHER_ROWS, cameras: dict[str, tuple[str, ...]] | None = None,
              config_dir: Path | None = None, camera_rows: Iterable[str] | None = None) -> list[Job]:
    """Every (world, teacher row, seed) of the study (``rows``: both teacher rows, or one, e.g. to split a
    study over two processes; on a drawn family also ``teacher_yaw``) and, with ``cameras`` (variant -> pafl-vision
    overrides, e.g. a field of view), every camera for the rows of ``camera_rows`` (default: every row; the others
    keep the current camera only); fails naming the world whose teacher is not shipped. A drawn family's jobs carry
    its student recipe's settings (``config_dir``/recipe/<family>/student_<row>.yaml)."""
    from pafl.checkpoints import run_checkpoint

    rows = tuple(rows)
    unknown = [r for r in rows if r not in DRAWN_ROWS]
    if unknown or not rows:
        raise ValueError(f"table3: rows {unknown or '[]'}: choose from {', '.join(DRAWN_ROWS)}")
    camera_rows = rows if camera_rows is None else tuple(camera_rows)
    if set(camera_rows) - set(rows):
        raise ValueError(f"table3: --hfov-rows {' '.join(r for r in camera_rows if r not in rows)}: not among "
                         f"--rows ({' '.join(rows)})")
    jobs = []
    for world in worlds:
        drawn = world in DRAWN_FAMILIES
        if world not in STUDENT_EXPERIMENTS and not drawn:
            raise ValueError(f"table3: world {world!r} has no student experiment; choose from "
                             f"{', '.join((*STUDENT_EXPERIMENTS, *DRAWN_FAMILIES))}")
        if not drawn and set(rows) - set(TEACHER_ROWS):
            raise ValueError(f"table3: {world}: the rows {' '.join(r for r in rows if r not in TEACHER_ROWS)} are a "
                             f"drawn family's ({', '.join(DRAWN_FAMILIES)})")
        shipped = manifest.get(world, {})
        missing = [r for r in (*TEACHER_ROWS, *rows) if r not in shipped]
        if missing:
            raise ValueError(f"table3: {world}: no shipped {' and '.join(dict.fromkeys(missing))} teacher in the "
                             "manifest")
        for row in rows:
            ckpt = run_checkpoint(shipped[row]).resolve()
            base = student_recipe_overrides(world, row, config_dir) if drawn else ()
            for variant, cam in (cameras if cameras and row in camera_rows else {"": ()}).items():
                sub = f"{variant}/" if variant else ""
                jobs += [Job(world, row, int(s), ckpt, out / world / f"{sub}{row}_s{int(s)}", variant,
                             (*base, *cam)) for s in seeds]
    return jobs


def student_recipe_overrides(family: str, row: str, config_dir: Path | None = None) -> tuple[str, ...]:
    """The overrides a drawn family's student of teacher ``row`` distils with: its recipe's
    (``configs/recipe/<family>/student_<...>.yaml``), less the teacher it names (the study's is the shipped one)."""
    from pafl.compose import config_dir as configs
    from pafl.recipes import load_recipe, recipe_file

    name = f"{family}/{STUDENT_OF[row]}"
    recipe = load_recipe(recipe_file(name, config_dir or configs()), name)
    overrides = [*recipe.overrides, *(o for st in recipe.stages for o in st.overrides)]
    return tuple(o for o in overrides if not o.startswith("student.teacher="))


def _job_config(job: Job, runs: int, subdir: str) -> str:
    """One job of the study as a ``# @package _global_`` config of the ``study`` group: its teacher, seed, run
    name, flights, the variant's overrides and its place under the sweep dir (``hydra.sweep.subdir``)."""
    from omegaconf import OmegaConf

    cfg = OmegaConf.from_dotlist([f"student.teacher={job.teacher}", f"seed={job.seed}",
                                  f"run_name={job.world}_{STUDENT_OF[job.row]}_s{job.seed}",
                                  *([] if job.world in DRAWN_FAMILIES else [f"eval.runs_per_case={runs}"]),
                                  "eval.plots=false", *(o for o in job.overrides if not _group(o))])
    cfg.hydra = {"sweep": {"subdir": subdir}}
    return "# @package _global_\n" + OmegaConf.to_yaml(cfg)


def _group(override: str) -> bool:
    """A config group choice (``world=drawn_rooms``): a job's config cannot hold one, the sweep's command line does."""
    return "." not in override.split("=", 1)[0]


def sweep_command(jobs: list[Job], runs: int, overrides: list[str], launcher: str | None = None
                  ) -> tuple[list[str], Path]:
    """One ``pafl-vision -m`` Hydra multirun over ``jobs`` (all of one world) on ``launcher``, and its sweep dir.

    Each job becomes an option of a ``study`` config group written under ``<sweep dir>/.study`` (the sweep dir is
    the jobs' common parent), so the multirun sweeps ``+study=<job>,<job>,...`` and each job lands in its own
    run dir; :func:`pafl.compose.sweep_overrides` shares the cores out on a parallel launcher.
    """
    from pafl.compose import sweep_overrides

    worlds = {j.world for j in jobs}
    if len(worlds) != 1:
        raise ValueError(f"table3: one sweep runs one world's student experiment (got {sorted(worlds)})")
    dirs = [j.run_dir.resolve() for j in jobs]
    root = Path(os.path.commonpath(dirs)) if len(dirs) > 1 else dirs[0].parent
    group = root / ".study" / "study"
    group.mkdir(parents=True, exist_ok=True)
    names = []
    for job, d in zip(jobs, dirs, strict=True):
        rel = d.relative_to(root).as_posix()
        names.append(re.sub(r"[^A-Za-z0-9_-]", "_", rel.replace("/", "__")))
        (group / f"{names[-1]}.yaml").write_text(_job_config(job, runs, rel))
    world = worlds.pop()
    groups = list(dict.fromkeys(o for j in jobs for o in j.overrides if _group(o)))
    cmd = [str(Path(sys.executable).with_name("pafl-vision")), "-m",
           f"experiment={STUDENT_EXPERIMENTS.get(world, 'drawn_student')}", *groups,
           "+study=" + ",".join(names), f"hydra.searchpath=[file://{group.parent}]", f"hydra.sweep.dir={root}",
           *sweep_overrides(launcher, len(jobs)), *overrides]
    return cmd, root


def run_study(jobs: list[Job], runs: int, overrides: list[str], prog: str, launcher: str | None = None
              ) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Distil and evaluate every job not done yet, one Hydra multirun per world (:func:`sweep_command`; ``--runs``
    decides the flights: an ``eval.runs_per_case`` among ``overrides`` is dropped), then :func:`aggregate` them
    all. The sweep's output goes to ``<sweep dir>/<prog>.log``."""
    todo = [j for j in jobs if not j.done(runs)]
    print(f"{prog}: {len(jobs)} students ({len(jobs) - len(todo)} already done)", flush=True)
    distilled = [j for j in todo if j.world in DRAWN_FAMILIES and j.distilled()]
    for j in distilled:  # e.g. a recipe's own student placed in the study as its seed: only its test flights are due
        fly_test_layouts(j, runs)
        print(f"{prog}: {j.run_dir}: distilled before; teacher and student flown on the test layouts", flush=True)
    todo = [j for j in todo if j not in distilled]
    for j in todo:  # a job stopped part-way left frames behind, which a new run into the same dir refuses
        if j.run_dir.exists():
            print(f"{prog}: {j.run_dir} holds an unfinished run (no evaluation with {runs} flights per case): "
                  f"removed, the job starts again", flush=True)
            shutil.rmtree(j.run_dir)
    extra = [o for o in overrides if not o.startswith("eval.runs_per_case=")]
    for world in dict.fromkeys(j.world for j in todo):
        cmd, root = sweep_command([j for j in todo if j.world == world], runs, extra, launcher)
        log = root / f"{prog}.log"
        print(f"{prog}:", " ".join(cmd), f"\n{prog}: its output: {log}", flush=True)
        with open(log, "a") as f:
            subprocess.run(cmd, check=True, stdout=f, stderr=subprocess.STDOUT)
    for j in todo:
        if j.world in DRAWN_FAMILIES:
            fly_test_layouts(j, runs)
            print(f"{prog}: {j.run_dir}: teacher and student flown on the test layouts", flush=True)
    return aggregate(jobs)


def fly_test_layouts(job: Job, runs: int) -> None:
    """A drawn family's job: its teacher and student on every case of the test layouts, ``runs`` flights each;
    written as one pooled case (``test``) per policy to ``eval/<teacher|student>/results.json``."""
    import statistics

    import yaml

    from pafl.dynamics import QuadParams
    from pafl.eval import generalise as gen
    from pafl.eval.evaluate import load_policy
    from pafl.eval.pmm import case_bounds
    from pafl.vision.pipeline import teacher_config
    from pafl.vision.student import student_policy_loader

    cfg = yaml.safe_load((job.run_dir / "config.yaml").read_text())
    world = cfg["world"]
    bank = gen.heldout_bank(world)
    bounds = case_bounds(bank, QuadParams.from_dict(dict(cfg["quad"])))
    student = sorted((job.run_dir / "student").glob("model_*.pt"))[-1]
    for who, run_cfg, ckpt, loader in (("teacher", teacher_config(cfg, job.teacher), job.teacher, load_policy),
                                       ("student", cfg, student, student_policy_loader)):
        flights, cases = gen.fly_policy(gen.flight_config(run_cfg, world, runs), bank, ckpt, loader, runs)
        row = gen.summarise(job.world, who, str(ckpt), bank, flights, cases, bounds)
        times = [f.time_s for f in flights if f.success]
        yaws = [f.yaw_error_deg for f in flights if f.yaw_error_deg is not None]
        out = job.run_dir / "eval" / who
        out.mkdir(parents=True, exist_ok=True)
        (out / "results.json").write_text(json.dumps({"split": "test", "cases": [{
            "case": "test", "success_rate": row.success_rate, "runs": runs, "flights": row.flights,
            "layouts": row.layouts, "seeds": row.seeds, "time_mean_s": row.time_mean_s,
            "time_std_s": statistics.pstdev(times) if times else None, "time_over_pmm": row.time_over_pmm,
            "yaw_error_deg_median": statistics.median(yaws) if yaws else None, "pmm_bound_s": None,
            "crash_rate": row.crash_rate}]}, indent=1))


def export_study(jobs: list[Job], out: Path, dest: Path) -> list[Path]:
    """What a shipped study keeps (``assets/table3*``): per job ``<world>/[<variant>/]<row>_s<seed>/eval_<who>.json``
    (its evaluations; a camera variant's jobs in a folder of their own, as in the study) and
    ``distill_validation.json`` (DAgger's rounds), the study's comparison files per world."""
    written = []
    for job in jobs:
        d = dest / job.world / job.variant / job.run_dir.name
        d.mkdir(parents=True, exist_ok=True)
        for src, name in ((job.run_dir / "eval" / "teacher" / "results.json", "eval_teacher.json"),
                          (job.run_dir / "eval" / "student" / "results.json", "eval_student.json"),
                          (job.run_dir / "distill" / "validation.json", "distill_validation.json")):
            if src.is_file():
                shutil.copy2(src, d / name)
                written.append(d / name)
    for world in dict.fromkeys(j.world for j in jobs):
        for name in ("comparison.json", "comparison.md", "comparison.png"):
            if (out / name).is_file():
                shutil.copy2(out / name, dest / world / name)
                written.append(dest / world / name)
    return written


def camera_of(job: Job) -> tuple[float, float]:
    """``(horizontal field of view, mount pitch)`` in degrees of the camera a job's student flew."""
    import yaml

    from pafl.sensors.depth import CameraConfig

    cam = CameraConfig.from_dict((yaml.safe_load((job.run_dir / "config.yaml").read_text())["sensor"] or {})
                                 .get("camera") or {})
    return round(cam.hfov_deg, 1), cam.mount_pitch_deg


def _cases(job: Job, who: str) -> list[dict[str, Any]]:
    """A job's ``who`` (teacher, student) evaluation: the run's ``eval/<who>/results.json``, or
    ``eval_<who>.json`` in a shipped study folder (``assets/table3``, ``assets/camera_study``)."""
    f = job.run_dir / "eval" / who / "results.json"
    return json.loads((f if f.is_file() else job.run_dir / f"eval_{who}.json").read_text())["cases"]


def aggregate(jobs: list[Job]) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """(rows, per-seed rows). A row per world, case and policy (the teacher and the student of each teacher
    row): ``success_mean`` over seeds with ``success_ci95_seeds`` (t interval over seeds), the pooled
    ``successes``/``flights`` with ``success_ci95_pooled`` (Wilson), ``time_mean_s`` ± ``time_std_s`` (over
    the successful flights of all seeds), ``yaw_error_deg`` (mean of the seeds' medians), the paper's figure.
    Per seed, a student also carries ``last3_spread_points``: how far its DAgger validation moved over the
    last 3 rounds."""
    per_seed: list[dict[str, Any]] = []
    for job in jobs:
        distill = job.run_dir / "distill" / "validation.json"  # DAgger's per-round validation (students)
        distill = distill if distill.is_file() else job.run_dir / "distill_validation.json"  # a shipped study's
        spread = json.loads(distill.read_text()).get("last3_spread_points") if distill.is_file() else None
        for who, policy in (("teacher", job.row), ("student", STUDENT_OF[job.row])):
            for c in _cases(job, who):
                case = c["case"] if job.world in DRAWN_FAMILIES else int(c["case"])  # drawn: "test", pooled
                per_seed.append({"variant": job.variant, "world": job.world, "case": case,
                                 "policy": policy, "seed": job.seed,
                                 "success_rate": c["success_rate"], "runs": int(c.get("flights", c["runs"])),
                                 "time_mean_s": c["time_mean_s"], "time_std_s": c["time_std_s"],
                                 "yaw_error_deg": c.get("yaw_error_deg_median"), "pmm_bound_s": c["pmm_bound_s"],
                                 "paper_success_pct": c.get("paper_success_pct"),
                                 "paper_time_s": c.get("paper_time_s"), "run_dir": str(job.run_dir),
                                 "last3_spread_points": spread if who == "student" else None})
    order = {p: i for i, p in enumerate(POLICY_ORDER)}
    variants = list(dict.fromkeys(j.variant for j in jobs))  # the study's order
    keys = sorted({(r["variant"], r["world"], r["case"], r["policy"]) for r in per_seed},
                  key=lambda k: (variants.index(k[0]), k[1], k[2], order[k[3]]))
    rows = []
    for variant, world, case, policy in keys:
        group = sorted((r for r in per_seed if (r["variant"], r["world"], r["case"], r["policy"]) ==
                        (variant, world, case, policy)), key=lambda r: r["seed"])
        rates = [r["success_rate"] for r in group]
        k = sum(round(r["success_rate"] * r["runs"]) for r in group)
        n = sum(r["runs"] for r in group)
        mean, lo, hi = t_interval(rates)
        wl, wh = wilson_interval(k, n)
        ok = [(r["time_mean_s"], r["time_std_s"], round(r["success_rate"] * r["runs"])) for r in group
              if r["time_mean_s"] is not None]
        t_mean = t_std = None
        if ok:  # pooled over every successful flight of every seed (each seed's mean and std, weighted by count)
            m = sum(c for *_, c in ok)
            t_mean = sum(t * c for t, _, c in ok) / m
            t_std = math.sqrt(sum(c * (s * s + (t - t_mean) ** 2) for t, s, c in ok) / m)
        yaws = [r["yaw_error_deg"] for r in group if r["yaw_error_deg"] is not None]
        rows.append({"variant": variant, "world": world, "case": case, "policy": policy, "name": PAPER_NAMES[policy],
                     "seeds": [r["seed"] for r in group], "success_per_seed": rates,
                     "last3_spread_per_seed": [r["last3_spread_points"] for r in group],
                     "success_mean": mean, "success_ci95_seeds": [lo, hi],
                     "successes": k, "flights": n, "success_ci95_pooled": [round(wl, 4), round(wh, 4)],
                     "time_mean_s": t_mean, "time_std_s": t_std,
                     "yaw_error_deg": sum(yaws) / len(yaws) if yaws else None,
                     "pmm_bound_s": group[0]["pmm_bound_s"], "paper_success_pct": group[0]["paper_success_pct"],
                     "paper_time_s": group[0]["paper_time_s"]})
    return rows, per_seed


def markdown(rows: list[dict[str, Any]]) -> str:
    """Table III-shaped markdown, one line per world (with its variant, e.g. a camera), case and policy."""
    lines = ["| World | Case | Policy | Seeds | Success per seed [%] | Mean success [%] (95 % t, seeds) | "
             "Pooled [%] (95 % Wilson, flights) | Flight time [s] | Yaw error [°] | DAgger last-3 spread [pts] | "
             "Paper: success [%], time [s] |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lo, hi = r["success_ci95_seeds"]
        wl, wh = r["success_ci95_pooled"]
        t = "–" if r["time_mean_s"] is None else f"{r['time_mean_s']:.2f} ± {r['time_std_s']:.2f}"
        yaw = "–" if r["yaw_error_deg"] is None else f"{r['yaw_error_deg']:.0f}"
        paper = "–" if r["paper_success_pct"] in (None, "") else \
            f"{r['paper_success_pct']}, {r['paper_time_s'] if r['paper_time_s'] not in (None, '') else '–'}"
        seeds = ", ".join(f"{100 * v:.0f}" for v in r["success_per_seed"])
        ci = f"[{100 * lo:.0f}–{100 * hi:.0f}]" if len(r["seeds"]) > 1 else "(one seed)"
        spread = ", ".join("–" if v is None else f"{v:.0f}" for v in r["last3_spread_per_seed"])
        where = r["world"] + (f" ({r['variant']})" if r.get("variant") else "")
        lines.append(f"| {where} | {r['case']} | {r['name']} | {len(r['seeds'])} | {seeds} | "
                     f"{100 * r['success_mean']:.0f} {ci} | {100 * r['successes'] / r['flights']:.0f} "
                     f"[{100 * wl:.0f}–{100 * wh:.0f}] of {r['flights']} | {t} | {yaw} | "
                     f"{spread if r['policy'].startswith('student') else '–'} | {paper} |")
    return "\n".join(lines) + "\n"


def world_summary(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """A line per (variant, world) and policy with every case pooled: ``successes``/``flights`` and their Wilson
    interval, the mean over seeds of each seed's success over the cases with its t interval; and, per
    (variant, world) and PA student (:data:`COMPARISONS`), ``pa_minus_nonpa``: its pooled rate minus its non-PA
    student's, with Newcombe's interval (flights treated as independent, which seeds only approximate), and
    ``pa_minus_yaw`` likewise against its hard-wired yaw student."""
    out = []
    groups = list(dict.fromkeys((r["variant"], r["world"]) for r in rows))
    for variant, world in groups:
        pooled: dict[str, dict[str, Any]] = {}
        for policy in POLICY_ORDER:
            rs = [r for r in rows if (r["variant"], r["world"], r["policy"]) == (variant, world, policy)]
            if not rs:
                continue
            k, n = sum(r["successes"] for r in rs), sum(r["flights"] for r in rs)
            seeds = rs[0]["seeds"]
            per_seed = [sum(r["success_per_seed"][i] for r in rs) / len(rs) for i in range(len(seeds))]
            mean, lo, hi = t_interval(per_seed)
            wl, wh = wilson_interval(k, n)
            pooled[policy] = {"variant": variant, "world": world, "policy": policy, "name": PAPER_NAMES[policy],
                              "cases": len(rs), "seeds": seeds, "success_per_seed": per_seed, "success_mean": mean,
                              "success_ci95_seeds": [lo, hi], "successes": k, "flights": n,
                              "success_ci95_pooled": [round(wl, 4), round(wh, 4)]}
        for pa_name, others in COMPARISONS.items():
            pa = pooled.get(pa_name)
            # the k_pa = 0 student, then learnt against hard-wired perception awareness
            for key, other in zip(("pa_minus_nonpa", "pa_minus_yaw"), (pooled.get(o) for o in others), strict=True):
                if pa and other:
                    pa[key] = list(difference_interval(pa["successes"], pa["flights"],
                                                       other["successes"], other["flights"]))
        out += pooled.values()
    return out


def summary_markdown(summary: list[dict[str, Any]]) -> str:
    """The per-world pooled table (:func:`world_summary`) and, per world, one sentence on the PA question (the paper's
    claim, PA student better than k_pa = 0: reproduced, refuted or not distinguishable) and, where the hard-wired
    yaw row flew, one on learnt against hard-wired perception awareness."""
    lines = ["| World | Policy | Cases | Success per seed, mean over cases [%] | Mean [%] (95 % t, seeds) | "
             "Pooled [%] (95 % Wilson, flights) | PA − non-PA student [points] (95 % Newcombe) |",
             "|---|---|---|---|---|---|---|"]
    verdicts = []
    for r in summary:
        lo, hi = r["success_ci95_seeds"]
        wl, wh = r["success_ci95_pooled"]
        diff = "–"
        where = r["world"] + (f" ({r['variant']})" if r["variant"] else "")
        told = " told the route" if r["policy"] in ROUTE_STUDENTS else ""
        if "pa_minus_nonpa" in r:
            d, dl, dh = (100 * v for v in r["pa_minus_nonpa"])
            diff = f"{d:+.1f} [{dl:+.1f}, {dh:+.1f}]"
            verdict = ("PA better: reproduced" if dl > 0 else "non-PA better: refuted" if dh < 0
                       else "not distinguishable")
            verdicts.append(f"{where}: PA student{told} {100 * r['successes'] / r['flights']:.1f} % vs non-PA, {diff} "
                            f"points: {verdict} at {r['flights']} flights each.")
        if "pa_minus_yaw" in r:
            d, dl, dh = (100 * v for v in r["pa_minus_yaw"])
            verdict = ("learnt better" if dl > 0 else "hard-wired better" if dh < 0 else "not distinguishable")
            verdicts.append(f"{where}: learnt PA vs hard-wired yaw student{told}, {d:+.1f} [{dl:+.1f}, {dh:+.1f}] "
                            f"points: {verdict}.")
        seeds = ", ".join(f"{100 * v:.0f}" for v in r["success_per_seed"])
        lines.append(f"| {where} | {r['name']} | {r['cases']} | {seeds} | {100 * r['success_mean']:.1f} "
                     f"[{100 * lo:.0f}–{100 * hi:.0f}] | {100 * r['successes'] / r['flights']:.1f} "
                     f"[{100 * wl:.1f}–{100 * wh:.1f}] of {r['flights']} | {diff} |")
    return "\n".join(lines + [""] + verdicts) + "\n"


def log_wandb(out: Path, rows: list[dict[str, Any]], per_seed: list[dict[str, Any]],
              summary: list[dict[str, Any]] | None = None) -> str:
    """The table, the per-seed rows (and the per-world summary) as wandb Tables in one offline run,
    ``job_type="ablation"``, grouped by the study's folder name (the sweep). Returns the run id."""
    import os

    import wandb

    os.environ.setdefault("WANDB_MODE", "offline")
    os.environ.setdefault("WANDB_SILENT", "true")
    run = wandb.init(project="pafl", group=out.name, job_type="ablation", dir=str(out), name=f"{out.name}-table3",
                     config={"worlds": sorted({r["world"] for r in rows}),
                             "seeds": sorted({s for r in rows for s in r["seeds"]})})
    cols = ["world", "case", "policy", "success_mean", "successes", "flights", "time_mean_s", "yaw_error_deg"]
    run.log({"table3/rows": wandb.Table(columns=[*cols, "ci_seeds_lo", "ci_seeds_hi"],
                                        data=[[r[c] for c in cols] + list(r["success_ci95_seeds"]) for r in rows])})
    scols = ["world", "case", "policy", "seed", "success_rate", "runs", "time_mean_s", "yaw_error_deg"]
    run.log({"table3/per_seed": wandb.Table(columns=scols, data=[[r[c] for c in scols] for r in per_seed])})
    if summary:
        wcols = ["world", "policy", "cases", "success_mean", "successes", "flights"]
        run.log({"table3/per_world": wandb.Table(
            columns=[*wcols, "pa_minus_nonpa", "diff_lo", "diff_hi"],
            data=[[r[c] for c in wcols] + list(r.get("pa_minus_nonpa") or [None] * 3) for r in summary])})
    run_id = run.id
    run.finish()
    return run_id
