"""When does perception awareness matter? PA and k_pa = 0 students over a grid of camera field of view and mount.

The paper gives no field of view; pafl's camera is 64 x 48 px with a 70 deg vertical (86 deg horizontal) field
of view, tilted up 45 deg on the students. The study distils, for every horizontal field of view of ``hfovs``
and mount pitch of ``pitches``, ``seeds`` students from each shipped teacher row of a world (PA and k_pa = 0,
:mod:`pafl.eval.table3`), flies each beside its teacher, and writes success against field of view with
intervals: ``camera_study.md``, ``camera_study.json``, ``camera_study.png``. ``pafl-camera-study`` /
``make camera-study`` run it; finished students are kept, so the same ``--out`` resumes.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import matplotlib
import matplotlib.pyplot as plt

from pafl.eval.stats import t_interval, wilson_interval
from pafl.eval.table3 import TEACHER_ROWS, Job, plan_jobs

# the rows of the study's tables, in order: each camera's students and teachers, then the route rows
STUDY_ORDER = ("student_nonpa", "student_pa", "state_nonpa", "teacher_pa", "student_yaw", "teacher_yaw",
               "student_nonpa_route", "student_route", "state_nonpa_route", "teacher_route", "student_yaw_route",
               "teacher_yaw_route")

HFOVS = (60.0, 90.0, 120.0)
PITCHES = (0.0, 45.0)


def vfov_for(hfov_deg: float, width: int, height: int) -> float:
    """The vertical field of view (degrees) of a pinhole ``width x height`` camera whose horizontal one is
    ``hfov_deg``: ``2 atan(tan(hfov / 2) * height / width)``."""
    if not 0.0 < hfov_deg < 180.0:
        raise ValueError(f"camera study: a horizontal field of view must lie in (0, 180) degrees (got {hfov_deg})")
    return math.degrees(2.0 * math.atan(math.tan(math.radians(hfov_deg) / 2.0) * height / width))


def variant_name(hfov: float, pitch: float) -> str:
    return f"hfov{hfov:g}_pitch{pitch:g}"


def settings(hfovs: Iterable[float], pitches: Iterable[float]) -> dict[str, tuple[float, float]]:
    """Variant name -> (horizontal field of view, mount pitch), degrees, in the study's order."""
    return {variant_name(float(h), float(p)): (float(h), float(p)) for h in hfovs for p in pitches}


def plan_study(manifest: dict[str, dict[str, Path]], world: str, hfovs: Iterable[float], pitches: Iterable[float],
               seeds: Iterable[int], out: Path, width: int = 64, height: int = 48,
               rows: Iterable[str] = TEACHER_ROWS) -> list[Job]:
    """Every (field of view, pitch, teacher row, seed): ``<out>/<variant>/<world>/<row>_s<seed>``."""
    jobs = []
    for name, (h, p) in settings(hfovs, pitches).items():
        cam = (f"sensor.camera.vfov_deg={vfov_for(h, width, height):.4f}", f"sensor.camera.mount_pitch_deg={p:g}")
        for j in plan_jobs(manifest, [world], seeds, out / name, rows):
            jobs.append(Job(j.world, j.row, j.seed, j.teacher, j.run_dir, variant=name, overrides=cam))
    return jobs


def study_rows(rows: list[dict[str, Any]], cameras: dict[str, tuple[float, float]]) -> list[dict[str, Any]]:
    """The rows of :func:`pafl.eval.table3.aggregate` pooled over the world's cases, one per variant (its camera
    from ``cameras``, :func:`settings`) and policy: success over all flights (Wilson) and the mean over seeds of
    the per-seed rates (t interval)."""
    out = []
    for variant in dict.fromkeys(r["variant"] for r in rows):
        for policy in STUDY_ORDER:
            group = [r for r in rows if r["variant"] == variant and r["policy"] == policy]
            if not group:
                continue
            k, n = sum(r["successes"] for r in group), sum(r["flights"] for r in group)
            per_seed = [sum(r["success_per_seed"][i] for r in group) / len(group)
                        for i in range(len(group[0]["seeds"]))]  # each seed's rate over the cases
            mean, lo, hi = t_interval(per_seed)
            wl, wh = wilson_interval(k, n)
            hfov, pitch = cameras[variant]
            out.append({"variant": variant, "hfov_deg": hfov, "pitch_deg": pitch, "policy": policy,
                        "seeds": len(per_seed), "success_per_seed": per_seed, "success_mean": mean,
                        "success_ci95_seeds": [lo, hi], "successes": k, "flights": n,
                        "success_ci95_pooled": [wl, wh]})
    return out


def markdown(srows: list[dict[str, Any]]) -> str:
    lines = ["| Horizontal FOV [°] | Mount pitch [°] | Policy | Seeds | Success per seed [%] | "
             "Mean [%] (95 % t, seeds) | Pooled [%] (95 % Wilson) |", "|---|---|---|---|---|---|---|"]
    for r in srows:
        lo, hi = r["success_ci95_seeds"]
        wl, wh = r["success_ci95_pooled"]
        ci = f"[{100 * lo:.0f}–{100 * hi:.0f}]" if r["seeds"] > 1 else "(one seed)"
        lines.append(f"| {r['hfov_deg']:g} | {r['pitch_deg']:g} | {r['policy']} | {r['seeds']} | "
                     f"{', '.join(f'{100 * v:.0f}' for v in r['success_per_seed'])} | {100 * r['success_mean']:.0f} "
                     f"{ci} | {100 * r['successes'] / r['flights']:.0f} [{100 * wl:.0f}–{100 * wh:.0f}] of "
                     f"{r['flights']} |")
    return "\n".join(lines) + "\n"


# (colour, label) of each student's line and each teacher's reference line; the route rows (told the floor plan's
# route, on walls-only guiding paths) in colours of their own
STUDENT_STYLES = {"student_pa": ("tab:blue", "PA student"), "student_nonpa": ("tab:orange", "k_pa = 0 student"),
                  "student_yaw": ("tab:green", "hard-wired yaw student"),
                  "student_route": ("tab:purple", "PA route student"),
                  "student_nonpa_route": ("tab:red", "k_pa = 0 route student"),
                  "student_yaw_route": ("tab:olive", "hard-wired yaw route student")}
TEACHER_STYLES = {"teacher_pa": ("tab:blue", "PA teacher"), "state_nonpa": ("tab:orange", "k_pa = 0 teacher"),
                  "teacher_yaw": ("tab:green", "hard-wired yaw teacher"),
                  "teacher_route": ("tab:purple", "PA route teacher"),
                  "state_nonpa_route": ("tab:red", "k_pa = 0 route teacher"),
                  "teacher_yaw_route": ("tab:olive", "hard-wired yaw route teacher")}


def plot(srows: list[dict[str, Any]], path: Path, title: str) -> Path:
    """Student success against horizontal field of view: PA and k_pa = 0, one line per mount pitch, with the
    pooled flights' Wilson interval as error bars."""
    matplotlib.use("Agg")

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    styles = {p: v for p, v in STUDENT_STYLES.items() if any(r["policy"] == p for r in srows)}
    pitches = sorted({r["pitch_deg"] for r in srows})
    n_series = len(styles) * len(pitches)
    lows = [100.0]
    for k, (policy, (colour, label)) in enumerate(styles.items()):
        for i, pitch in enumerate(pitches):
            marker, dash = "osd^v"[i % 5], ("--", "-", ":", "-.")[i % 4]
            pts = sorted(((r["hfov_deg"], r) for r in srows if r["policy"] == policy and r["pitch_deg"] == pitch),
                         key=lambda t: t[0])
            if not pts:
                continue
            dodge = 1.2 * (k * len(pitches) + i - (n_series - 1) / 2)  # degrees, so that equal points stay apart
            x = [h + dodge for h, _ in pts]
            y = [100 * r["successes"] / r["flights"] for _, r in pts]
            lo = [100 * r["success_ci95_pooled"][0] for _, r in pts]
            hi = [100 * r["success_ci95_pooled"][1] for _, r in pts]
            lows += lo
            ax.errorbar(x, y, yerr=[[a - b for a, b in zip(y, lo)], [b - a for a, b in zip(y, hi)]], color=colour,
                        marker=marker, linestyle=dash, capsize=3, label=f"{label}, pitch {pitch:g}°")
    # the state teachers see no camera: one rate each, drawn as a reference
    for policy, (colour, label) in TEACHER_STYLES.items():
        group = [r for r in srows if r["policy"] == policy]
        if group:
            rate = 100 * sum(r["successes"] for r in group) / sum(r["flights"] for r in group)
            ax.axhline(rate, color=colour, linestyle=":", linewidth=1, label=f"{label} (state), {rate:.0f} %")
    fovs = sorted({r["hfov_deg"] for r in srows})
    if fovs:  # the fields of view asked, with room either side (one alone would fill the axis with the dodge)
        ax.set_xlim(fovs[0] - 15.0, fovs[-1] + 15.0)
        ax.set_xticks(fovs)
    ax.set_xlabel("horizontal field of view [°]")
    ax.set_ylabel("student success [%] (95 % Wilson, pooled flights)")
    ax.set_ylim(max(-5.0, 10 * math.floor(min(lows) / 10) - 5), 105)
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
