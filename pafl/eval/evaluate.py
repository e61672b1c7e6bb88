"""``evaluate``: fly a checkpoint on every case, write results.json, a Table I-shaped Markdown
table, trajectory plots, and (with the wandb logger) a wandb Table and images in the training run."""

from __future__ import annotations

import csv
import json
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import torch
from tqdm import tqdm

from pafl.dynamics import QuadParams
from pafl.eval.flights import CaseResult, evaluation_env, fly_case
from pafl.eval.plots import plot_trajectories
from pafl.eval.pmm import doorway_bound_for_case, pmm_bound_for_case
from pafl.eval.video import flight_gif
from pafl.experiment import build_world, eval_cases, eval_settings
from pafl.guards import build_guard
from pafl.registry import split_section
from pafl.runner import SafeOnPolicyRunner, runner_config
from pafl.transfer import perturbations_for
from pafl.vision.student import is_student_checkpoint, student_policy_loader
from pafl.worlds.bank import bank_of

PAPER_TABLE = Path(__file__).with_name("paper_table1.csv")
PolicyLoader = Callable[[dict[str, Any], "str | Path", Any], Callable[[Any], Any]]


def load_policy(cfg: dict[str, Any], checkpoint: str | Path, env):
    """The deterministic actor of a PPO checkpoint, through rsl-rl's runner (no logging; weights-only load)."""
    runner = SafeOnPolicyRunner(env, runner_config(cfg, "eval") | {"logger": "tensorboard"}, log_dir=None,
                            device=str(cfg["device"]))
    runner.load(str(checkpoint), map_location=str(cfg["device"]))
    return runner.get_inference_policy()


def paper_rows() -> dict[tuple[str, int], dict[str, str]]:
    with PAPER_TABLE.open() as f:
        return {(r["world"], int(r["case"])): r for r in csv.DictReader(f)}


def student_or_teacher(checkpoint: str | Path, policy_loader: PolicyLoader | None, label: str
                       ) -> tuple[PolicyLoader, str]:
    """The loader for ``checkpoint`` (a pafl vision student's, else :func:`load_policy`) and its row label:
    a student's rows read "student" where the caller kept the default label "teacher"."""
    if policy_loader is not None:
        return policy_loader, label

    if is_student_checkpoint(checkpoint):
        return student_policy_loader, ("student" if label == "teacher" else label)
    return load_policy, label


def evaluate(cfg: dict[str, Any], checkpoint: str | Path, out_dir: str | Path, label: str = "teacher",
             progress: bool = True, policy_loader: PolicyLoader | None = None) -> list[dict[str, Any]]:
    """Fly ``cfg["eval"]["runs_per_case"]`` episodes per case; returns one summary per case.

    ``policy_loader(cfg, checkpoint, env) -> policy`` is called with each case's env (it may attach a
    camera to it); None picks one by checkpoint type (:func:`student_or_teacher`). A policy with a
    ``summary()`` method adds its dict to each case's row (the classical policy: its plan's time).
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    ev = eval_settings(cfg)
    runs = int(ev.runs_per_case)
    world = build_world(cfg, str(cfg["device"]))
    if bank_of(world) is not None:
        raise ValueError(f"world '{world.name}' draws a layout per env ({len(world.cases)} cases): fly a policy on "
                         "a drawn world's unseen test layouts with pafl-generalise (make generalise)")
    cases = eval_cases(cfg, world)
    quad = QuadParams.from_dict(dict(cfg["quad"]))
    paper = paper_rows()
    loader, label = student_or_teacher(checkpoint, policy_loader, label)
    summaries = []
    bar = _progress(len(cases), progress, f"eval {world.name}")
    for c in cases:
        env = evaluation_env(cfg, c, runs, world=world)
        policy = loader(cfg, checkpoint, env)
        transfer = perturbations_for(cfg.get("transfer"), env, seed=int(cfg["seed"]) + 2000 + c)
        guard = build_guard(cfg.get("guard"), quad, world, runs, env.device)  # the nominal model
        judge = build_guard(cfg.get("guard"), env.dyn.quad, world, runs, env.device)  # the flown vehicle
        res = CaseResult(world.name, c, world.case(c).name, fly_case(env, policy, transfer, guard, judge),
                         guard=split_section(cfg.get("guard"), "guard")[0])
        s = res.summary()
        s["label"] = label
        s["start"] = ev.start  # None: around the case start; else the point of the path every flight started at
        s.update(getattr(policy, "summary", dict)())  # a non-learned policy's own fields (plan_time_s, ...)
        s["pmm_bound_s"] = pmm_bound_for_case(world, world.case(c), quad)
        if world.doorways:  # a walled map (Office): the bound through its doorways, which Table I judges against
            s["doorway_bound_s"] = doorway_bound_for_case(world, world.case(c), quad, float(cfg["env"]["clearance"]))
        s["path_length_m"] = env.path.length
        ref = paper.get((world.name, c))
        col = str(ev.paper)
        s["paper_policy"] = col
        s["paper_time_s"] = ref.get(f"{col}_time_s") if ref else None
        s["paper_success_pct"] = ref.get(f"{col}_success_pct") if ref else None
        if ev.plots:
            path = env.path  # this case's guiding path (path.per_case included), as flown
            trajs = [{"pos": f.pos.numpy(), "vel": f.vel.numpy(), "success": f.success} for f in res.flights]
            s["plots"] = [str(p) for p in plot_trajectories(
                world, trajs, path=path.vertices.cpu().numpy(),
                title=f"{world.name} {world.case(c).name} ({label}): {100 * res.success_rate:.0f} % success",
                out_png_prefix=str(out / f"{world.name}_case{c}_{label}"))]
            s["videos"] = [str(_flight_video(env, c, res, path, out / f"{world.name}_case{c}_{label}_flight.gif",
                                             f"{world.name} {world.case(c).name} ({label})"))]
        summaries.append(s)
        bar.update(1)
    bar.close()
    (out / "results.json").write_text(json.dumps({"checkpoint": str(checkpoint), "cases": summaries}, indent=2))
    (out / "table.md").write_text(markdown_table(summaries))
    return summaries


def markdown_table(rows: list[dict[str, Any]]) -> str:
    """Rows shaped like the paper's Table I: success and flight time per world and case (plus the
    guard's interventions, out of the runs, when a guard watched)."""
    guarded = any(r.get("guarded") for r in rows)
    lines = ["| World | Case | Policy | Success [%] | Flight time [s] | PMM bound [s] | Paper: success [%], time [s] |"
             + (" Guard interventions |" if guarded else ""),
             "|---|---|---|---|---|---|---|" + ("---|" if guarded else "")]
    for r in rows:
        t = f"{r['time_mean_s']:.2f} ± {r['time_std_s']:.2f}" if r["time_mean_s"] is not None else "–"
        paper = (f"{r['paper_success_pct']}, {r['paper_time_s']} ({r['paper_policy']})"
                 if r.get("paper_time_s") else "–")
        lines.append(f"| {r['world']} | {r['case']} | {r.get('label', '')} | {100 * r['success_rate']:.0f} | {t} | "
                     f"{r['pmm_bound_s']:.2f} | {paper} |"
                     + (f" {r.get('interventions', 0)} / {r['runs']} |" if guarded else ""))
    starts = {str(r["start"]) for r in rows if r.get("start")}
    if starts:  # eval.start: the flights began part-way along the path, the bound and the paper fly the whole case
        lines += ["", f"Every flight started on the guiding path at {', '.join(sorted(starts))} (eval.start): its "
                  "time is from there; the PMM bound and the paper's figures are the whole case's."]
    return "\n".join(lines) + "\n"


def log_to_wandb(run_dir: Path, rows: list[dict[str, Any]], cfg: dict[str, Any] | None = None,
                 checkpoint: str | Path | None = None) -> str | None:
    """Log an evaluation to wandb as its own run, ``job_type="eval"``, in the group of the training run (its id,
    from ``<run dir>/wandb_run.json``), so that it never shares the training run's id or step counter: scalar
    ``eval/*`` metrics (overall and per case), the Table I-shaped ``eval/table_I``, the plots and a GIF of one
    flight per case. Returns the evaluation run's id (None when the training run had no wandb run)."""
    info = Path(run_dir) / "wandb_run.json"
    if not info.is_file():
        return None

    import wandb

    meta = json.loads(info.read_text())
    os.environ.setdefault("WANDB_MODE", "offline")
    os.environ.setdefault("WANDB_SILENT", "true")
    run = wandb.init(project=meta["project"], group=meta["id"], job_type="eval", dir=str(run_dir),
                     name=f"{meta.get('name') or meta['id']}-eval",
                     config={"train_run_id": meta["id"], "checkpoint": str(checkpoint or ""), "pafl": cfg or {}})
    run.log(eval_metrics(rows))
    cols = ["world", "case", "label", "runs", "success_rate", "time_mean_s", "time_std_s", "pmm_bound_s"]
    run.log({"eval/table_I": wandb.Table(columns=cols, data=[[r.get(c) for c in cols] for r in rows])})
    for r in rows:
        for p in r.get("plots", []):
            run.log({f"eval/{Path(p).stem}": wandb.Image(p)})
        for v in r.get("videos", []):
            run.log({f"eval/{Path(v).stem}": wandb.Video(v, format="gif")})
    run_id = run.id
    run.finish()
    return run_id


def eval_metrics(rows: list[dict[str, Any]]) -> dict[str, float]:
    """Scalar ``eval/*`` metrics: success over every run, and per case success, mean time and PMM bound."""
    runs = sum(r["runs"] for r in rows)
    out = {"eval/success_rate": sum(r["success_rate"] * r["runs"] for r in rows) / max(runs, 1)}
    for r in rows:
        c = f"{r['world']}_case{r['case']}"
        out[f"eval/success_rate/{c}"] = float(r["success_rate"])
        if r.get("time_mean_s") is not None:
            out[f"eval/time_mean_s/{c}"] = float(r["time_mean_s"])
        out[f"eval/pmm_bound_s/{c}"] = float(r["pmm_bound_s"])
    return out


def _flight_video(env, case: int, res: CaseResult, path, out: Path, title: str) -> Path:
    """A GIF of one flight of the case (the first success, else the first flight); beside the top view, what the
    env's depth camera saw along it when the env has one (a vision student's evaluation)."""
    f = next((f for f in res.flights if f.success), res.flights[0])
    depth, max_range = None, None
    if env.sensor is not None and f.quat is not None:
        with torch.no_grad():
            depth = torch.as_tensor(env.sensor.render(f.pos.to(env.device), f.quat.to(env.device), noise=False))
        depth = depth.reshape(len(f.pos), *depth.shape[-2:]).cpu().numpy()
        max_range = float(getattr(getattr(env.sensor, "cam", None), "max_range", depth.max()))
    return flight_gif(env.world, env.world.case(case), f.pos.numpy(), out, path=path.vertices.cpu().numpy(),
                      depth=depth, max_range=max_range, title=f"{title}: {f.outcome}, {f.time_s:.2f} s")


def _progress(total: int, enabled: bool, desc: str):
    return tqdm(total=total, desc=desc, disable=not enabled, leave=False)

