"""The vision pipeline from one config: teacher checkpoint -> frames -> autoencoder -> student -> evaluation.

Run dir layout (``pafl-vision experiment=columns_student``)::

    config.yaml                  the resolved config
    data/                        FrameStore: every collected record (index.json + shards)
    autoencoder/                 encoder.pt, metrics.json, reconstructions.png
    student/                     model_<rounds>.pt, config.yaml   (pafl-eval / pafl-latency take this dir)
    eval/teacher/, eval/student/ evaluate()'s outputs for each policy
    table.md, results.json       teacher vs student, Table I-shaped; every figure of the run
"""

from __future__ import annotations

import copy
import inspect
import json
import time
from pathlib import Path
from typing import Any

import torch
import yaml

from pafl.experiment import build_world, check_root
from pafl.registry import DISTILLERS, STUDENTS, RegistryError, check_keys, from_section, split_section
from pafl.settings import CollectConfig
from pafl.worlds.bank import bank_of, drawn_world

# student.*: the pipeline's keys; the rest are the registered model's parameters
PIPELINE_KEYS = {"name", "teacher", "collect", "threads", "from_run", "init_checkpoint"}
ENCODER_TRAIN_KEYS = {"epochs", "batch_size", "lr", "val_fraction"}  # train_autoencoder's own parameters
TEACHER_MUST_MATCH = ("world", "quad", "dynamics")
# The paper's column for a student distilled from a teacher quoting ``eval.paper`` (Tables I and III).
STUDENT_PAPER = {"teacher_pa": "student_pa", "state_nonpa": "student_nonpa"}


def collect_config(st: dict[str, Any]) -> CollectConfig:
    """``student.collect`` (None: the defaults), strictly."""
    return from_section(CollectConfig, st.get("collect"), "student.collect")


def resolve_path(path: str | Path) -> Path:
    """``path`` as given, else relative to the repository root (the shipped assets)."""
    p = Path(path)
    if p.exists() or p.is_absolute():
        return p
    root = Path(__file__).resolve().parents[2]
    return root / p if (root / p).exists() else p


def student_params(st: dict[str, Any]) -> dict[str, Any]:
    """The registered student's parameters: ``student`` less the pipeline's keys."""
    return {k: copy.deepcopy(v) for k, v in st.items() if k not in PIPELINE_KEYS}


def check_vision_config(cfg: dict[str, Any]) -> None:
    """Fail before any work on: unknown keys of ``student`` (the registered model's signature), ``student.collect``,
    ``encoder.train``; a camera outside its bounds (``sensor.camera``); a missing teacher checkpoint, or one
    whose run (its ``config.yaml``) flew another world, drone or dynamics (``student.teacher``)."""
    check_root(cfg)
    st = cfg.get("student") or {}
    name = st.get("name")
    if name in (None, "none"):
        raise RegistryError(f"student: the vision pipeline needs a student (registered: "
                            f"{', '.join(STUDENTS.names())})")
    STUDENTS.check_params(name, student_params(st), provided=("encoder", "latent_dim", "max_range"))
    check_route_input(cfg)
    col = collect_config(st)
    check_keys((cfg.get("encoder") or {}).get("train"), ENCODER_TRAIN_KEYS, "encoder.train")
    noise = col.action_noise or 0.0
    if float(noise) < 0.0:
        raise ValueError(f"student.collect.action_noise: a standard deviation >= 0 (got {noise})")
    check_camera(cfg)
    DISTILLERS.check_section(cfg["distill"], "distill")
    ckpt = resolve_path(st["teacher"]) if st.get("teacher") else None
    if ckpt is None or not ckpt.is_file():
        raise FileNotFoundError(f"student.teacher: no checkpoint at {st.get('teacher')!r}")
    teacher_config(cfg, ckpt)
    if st.get("from_run"):
        check_from_run(cfg, Path(st["from_run"]), ckpt)
    if st.get("init_checkpoint"):
        from pafl.vision.student import load_student

        if not resolve_path(st["init_checkpoint"]).is_file():
            raise FileNotFoundError(f"student.init_checkpoint: no student checkpoint at {st['init_checkpoint']!r}")
        kind = load_student(resolve_path(st["init_checkpoint"]))[1].get("student", "mlp")
        if kind != name:
            raise ValueError(f"student.init_checkpoint: {st['init_checkpoint']} is a '{kind}' student, not '{name}'")


def check_route_input(cfg: dict[str, Any]) -> None:
    """A student may be told the guiding path (``student.inputs`` with ``route``) only where that path is a floor
    plan's: on a drawn bank routed around its structure. Elsewhere it was planned around every obstacle and would
    tell the student where they are."""
    if "route" not in ((cfg.get("student") or {}).get("inputs") or ()):
        return
    world = _filled(cfg, "world") or {}
    if world.get("name") != "drawn" or world.get("route_around") != "structure":
        raise ValueError("student.inputs: 'route' tells the student the guiding path, which this world plans around "
                         "every obstacle; it needs a drawn world whose paths keep clear of its structure only "
                         f"(world.route_around=structure; this world: {world.get('name')!r}, route_around "
                         f"{world.get('route_around')!r})")


def check_from_run(cfg: dict[str, Any], src: Path, teacher: Path) -> None:
    """``student.from_run``: a vision run dir with frames and an autoencoder, flown in this experiment's world,
    drone, dynamics and camera and labelled by the same teacher."""
    need = [src / "data" / "index.json", src / "autoencoder" / "encoder.pt", src / "config.yaml"]
    missing = [str(p) for p in need if not p.is_file()]
    if missing:
        raise FileNotFoundError(f"student.from_run: {src} is not a vision run (missing {missing})")
    from pafl.vision.student import STATE_DIM

    width = json.loads((src / "data" / "index.json").read_text())["fields"]["student"]["shape"]
    if list(width) != [STATE_DIM]:
        raise ValueError(f"student.from_run: {src}'s frames hold a state of {width} numbers, saved before the route "
                         f"joined it; this version records {STATE_DIM} (collect them again)")
    run = yaml.safe_load((src / "config.yaml").read_text())
    differ = [k for k in (*TEACHER_MUST_MATCH, "sensor", "encoder") if _filled(run, k) != _filled(cfg, k)]
    if differ:
        raise ValueError(f"student.from_run: {src} was flown with other {differ} than this experiment's")
    if resolve_path(run["student"]["teacher"]).resolve() != teacher.resolve():
        raise ValueError(f"student.from_run: {src} was labelled by {run['student']['teacher']}, not by "
                         f"student.teacher {teacher}")


def check_camera(cfg: dict[str, Any]) -> None:
    """``sensor.camera`` within its bounds (field of view in (0°, 180°), ...), with the full key in the message."""
    from pafl.sensors.depth import CameraConfig

    name, params = split_section(cfg.get("sensor"), "sensor")
    if name == "none":
        raise ValueError("the vision pipeline needs a camera: set sensor=depth")
    try:
        CameraConfig.from_dict(params.get("camera") or {})
    except (TypeError, ValueError) as e:
        raise ValueError(f"sensor.camera: {e}".replace("camera: vfov_deg", "sensor.camera.vfov_deg")) from None


def teacher_config(cfg: dict[str, Any], checkpoint: Path) -> dict[str, Any]:
    """The experiment's config with the teacher run's ``algo``, ``eval.paper``, ``path``, ``env.observation`` and
    ``env.action`` (from ``config.yaml`` beside the checkpoint); fails where the teacher flew another world, drone
    or dynamics."""
    f = checkpoint.parent / "config.yaml"
    if not f.is_file():
        raise FileNotFoundError(f"teacher: no config.yaml beside {checkpoint}")
    run = yaml.safe_load(f.read_text())
    _check_drawn_worlds(run.get("world") or {}, cfg.get("world") or {}, checkpoint)
    pairs = {k: (_compared(cfg, k), _compared(run, k)) for k in TEACHER_MUST_MATCH}
    differ = [k for k, (mine, theirs) in pairs.items() if mine != theirs]
    if differ:
        k = differ[0]
        mine, theirs = pairs[k]
        if k == "world" and isinstance(mine, dict) and isinstance(theirs, dict) and mine.get("name") == "drawn":
            sub = next(s for s in sorted(set(mine) | set(theirs)) if mine.get(s) != theirs.get(s))  # a drawn bank's key
            raise ValueError(f"student.teacher: {checkpoint} was trained with other world.{sub} than this "
                             f"experiment's (its: {theirs.get(sub)!r}; this experiment's: {mine.get(sub)!r})")
        what = {"world": lambda c: (c.get("world") or {}).get("file") or (c.get("world") or {}).get("name")
                }.get(k, lambda c: "see its config.yaml")
        raise ValueError(f"student.teacher: {checkpoint} was trained with other {differ} than this experiment's "
                         f"(its {k}: {what(run)!r}; this experiment's: {what(cfg)!r})")
    # the teacher labels right only in the observation frame it learnt in (a multi-case teacher: case_rel)
    from pafl.env.flight_env import EnvConfig

    default = EnvConfig.obs_frame  # runs saved before env.obs_frame existed observed in it
    frame, ours = (run.get("env") or {}).get("obs_frame", default), (cfg.get("env") or {}).get("obs_frame", default)
    if frame != ours:
        raise ValueError(f"env.obs_frame: the teacher {checkpoint} observes in the {frame!r} frame, this experiment's "
                         f"env in {ours!r}; set env.obs_frame={frame}")
    out = copy.deepcopy(cfg)
    out["algo"] = copy.deepcopy(run["algo"])
    out["eval"]["paper"] = (run.get("eval") or {}).get("paper", "teacher_pa")
    # a state teacher follows the guiding paths it trained on (it sees no obstacles): it labels, and its row is
    # flown, on the paths of its run's path.* settings (path.per_case included), whatever this experiment's are
    if run.get("path") is not None:
        out["path"] = copy.deepcopy(run["path"])
    # ... and it labels right only from the observation it learnt on (a drawn-world teacher's: perceive)
    if (run.get("env") or {}).get("observation") is not None:
        out["env"]["observation"] = copy.deepcopy(run["env"]["observation"])
    # ... and its labels are commands for the action layer it flew (env.action: a hard-wired yaw teacher's yaw rate
    # is replaced by the layer), so the student flies through the same layer
    if (run.get("env") or {}).get("action") is not None:
        out["env"]["action"] = copy.deepcopy(run["env"]["action"])
    return out


def _filled(cfg: dict[str, Any], key: str) -> Any:
    """``cfg[key]``; of a drawn world with its defaults filled in (a key a run's config does not name, saved before
    the key existed, holds its default)."""
    sec = cfg.get(key)
    if key == "world" and isinstance(sec, dict) and sec.get("name") == "drawn":
        defaults = {k: p.default for k, p in inspect.signature(drawn_world).parameters.items()
                    if p.default is not inspect.Parameter.empty}
        return {**defaults, **sec}
    return sec


def _compared(cfg: dict[str, Any], key: str) -> Any:
    """What of ``cfg[key]`` a student must share with its teacher: everything, but of a drawn world its family and
    generator settings, not which seeds its splits hold (the student may distil on fewer or other training
    layouts; the splits' disjointness is checked where the bank is built)."""
    sec = _filled(cfg, key)
    if key == "world" and isinstance(sec, dict) and sec.get("name") == "drawn":
        return {k: v for k, v in sec.items() if k not in ("splits", "split", "max_redraws")}
    return sec


def _check_drawn_worlds(teacher: dict[str, Any], student: dict[str, Any], checkpoint: Path) -> None:
    """A student of a drawn world distils on its training layouts only, from a teacher trained on the same family."""
    if student.get("name") != "drawn":
        return
    if student.get("split", "train") != "train":
        raise ValueError(f"world.split={student.get('split')!r}: a student distils on the training layouts only "
                         "(world.splits.train); the val and test layouts are never trained on")
    fam, tfam = (student.get("family") or {}).get("name"), (teacher.get("family") or {}).get("name")
    if teacher.get("name") != "drawn" or fam != tfam:
        raise ValueError(f"world.family: the teacher {checkpoint} was trained on "
                         f"{tfam or teacher.get('file') or teacher.get('name')!r}, this student distils on drawn "
                         f"{fam!r} layouts; distil from a teacher of the same family")


def student_paper(tcfg: dict[str, Any]) -> str:
    """The paper column a student of the teacher config ``tcfg`` is compared with."""
    return STUDENT_PAPER.get(tcfg["eval"]["paper"], "student_pa")


def load_teacher(checkpoint: Path, actor_cfg: dict[str, Any], obs) -> torch.nn.Module:
    """The PPO actor (deterministic output, eval mode) from ``actor_state_dict``; obs group ``teacher``."""
    from rsl_rl.utils import resolve_class

    cls, kw = resolve_class(actor_cfg)
    actor = cls(obs, {"teacher": ["teacher"]}, "teacher", 4, **kw)
    from pafl.checkpoints import CheckpointError, load_checkpoint

    state = load_checkpoint(checkpoint, map_location="cpu")
    if not isinstance(state, dict) or "actor_state_dict" not in state:
        raise CheckpointError(f"checkpoint {checkpoint} is not a PPO teacher checkpoint (no actor_state_dict)")
    actor.load_state_dict(state["actor_state_dict"])
    return actor.eval()


def run_pipeline(cfg: dict[str, Any], run_dir: str | Path, progress: bool = True) -> dict[str, Any]:
    """Everything from one config; returns (and writes) ``results.json``'s content."""
    from pafl.training import seed_everything
    from pafl.vision.autoencoder import build_encoder, frozen_encoder, reconstruction_png, train_autoencoder
    from pafl.vision.data import FrameStore, build_camera, collect, record_fields, vision_env
    from pafl.vision.distill import DistillContext
    from pafl.vision.student import build_student, save_student

    t0 = time.time()
    check_vision_config(cfg)
    st = cfg["student"]
    ckpt = resolve_path(st["teacher"])
    tcfg = teacher_config(cfg, ckpt)
    # every env of the run on the teacher's guiding paths, with its observation (teacher_config)
    cfg = {**cfg, "path": tcfg["path"], "env": tcfg["env"]}
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    (run_dir / "config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    seed = int(cfg["seed"])
    seed_everything(seed)
    world = build_world(cfg, str(cfg["device"]))
    camera = build_camera(cfg, world)
    h, w, max_range = int(camera.cam.height), int(camera.cam.width), float(camera.cam.max_range)
    col = collect_config(st)
    n = int(col.num_envs)
    spread = col.start_spread

    def make_env(num_envs: int, env_seed: int):
        c = copy.deepcopy(cfg)
        if spread is not None:
            c["env"]["start_spread"] = float(spread)
        return vision_env(c, num_envs, env_seed, world=world, camera=camera)

    env = make_env(n, seed)
    drawn = bank_of(world) is not None  # a drawn world: validated and evaluated on its validation layouts
    # The student trains on student.threads torch threads (1: no oversubscription on a shared CPU).
    torch.set_num_threads(int(st["threads"]))
    teacher = load_teacher(ckpt, tcfg["algo"]["actor"], env.get_observations())
    timings: dict[str, float] = {}

    enc_spec = {k: v for k, v in cfg["encoder"].items() if k != "train"}
    if st.get("from_run"):  # 1-2. another run's frames (every round of it) and autoencoder, copied
        store, ae, ae_metrics, flown = reuse_run(Path(st["from_run"]), run_dir, enc_spec, h, w)
        print(f"from_run: {len(store)} records and the autoencoder of {st['from_run']}", flush=True)
    else:
        # 1. frames flown by the teacher
        t = time.time()
        store = FrameStore.create(run_dir / "data", record_fields(h, w, env.num_obs))
        flown = collect(env, teacher, store, int(col.steps), meta={"round": 0, "beta": 1.0},
                        progress=progress, action_noise=float(col.action_noise or 0.0))
        timings["collect_s"] = time.time() - t
        print(f"collect: {len(store)} records in {timings['collect_s']:.0f} s, teacher success "
              f"{flown['success_rate']:.2f} over {flown['episodes']} episodes", flush=True)

        # 2. autoencoder
        t = time.time()
        ae = build_encoder(enc_spec, h, w)
        ae_metrics = train_autoencoder(ae, store.load("depth"), max_range, seed=seed, progress=progress,
                                       **cfg["encoder"].get("train", {}))
        (run_dir / "autoencoder").mkdir(exist_ok=True)
        torch.save({"encoder": enc_spec, "height": h, "width": w, "state_dict": ae.state_dict()},
                   run_dir / "autoencoder" / "encoder.pt")
        (run_dir / "autoencoder" / "metrics.json").write_text(json.dumps(ae_metrics, indent=2))
        png = reconstruction_png(ae, store.load("depth")[-ae_metrics["val_frames"]:], max_range,
                                 run_dir / "autoencoder" / "reconstructions.png")
        timings["autoencoder_s"] = time.time() - t
        print(f"autoencoder: held-out mse {ae_metrics['val_mse']:.5f} (mean image "
              f"{ae_metrics['val_mse_mean_image']:.5f}), train mse {ae_metrics['train_mse']:.5f}, "
              f"{timings['autoencoder_s']:.0f} s; {png}", flush=True)

    # 3. student
    t = time.time()
    student = build_student(st["name"], frozen_encoder(ae), ae.latent_dim, max_range, **student_params(st))
    ctx = DistillContext(teacher=teacher, teacher_checkpoint=ckpt, teacher_actor=tcfg["algo"]["actor"],
                         student=student, store=store, make_env=make_env, num_envs=n, run_dir=run_dir,
                         encoder_spec=enc_spec, image_hw=(h, w), seed=seed, progress=progress,
                         action_noise=float(col.action_noise or 0.0),
                         validation_env=bank_validation_env(cfg) if drawn else None)
    first = store.collections()[0].size  # the normaliser's statistics: the teacher-flown round 0
    student.fit_normaliser(ctx.embeddings()[:first], torch.from_numpy(store.load("student")[:first]))
    if st.get("init_checkpoint"):  # start from a saved student's weights and normaliser (same kind and shape)
        init_from(student, resolve_path(st["init_checkpoint"]))
    name = split_section(cfg["distill"], "distill")[0]
    history = DISTILLERS.build_section(cfg["distill"], "distill").run(ctx)
    rounds = max(r["round"] for r in history)
    student_ckpt = save_student(student, run_dir / "student" / f"model_{rounds}.pt", enc_spec, h, w,
                                info={"distill": name, "history": history})
    scfg = copy.deepcopy(cfg)
    scfg["eval"]["paper"] = student_paper(tcfg)  # pafl-eval on the student dir quotes the paper's student column
    (run_dir / "student" / "config.yaml").write_text(yaml.safe_dump(scfg, sort_keys=False))
    timings["distill_s"] = time.time() - t
    print(f"distill ({name}): {timings['distill_s']:.0f} s; {student_ckpt}", flush=True)

    # 4. evaluation: teacher and student on the same starts
    t = time.time()
    if drawn:
        rows = evaluate_bank(cfg, tcfg, ckpt, student_ckpt, run_dir)
        bar = bank_bar(rows)
    else:
        rows = evaluate_both(cfg, tcfg, ckpt, student_ckpt, run_dir, progress)
        bar = bar_check(rows)
    timings["eval_s"] = time.time() - t
    timings["total_s"] = time.time() - t0
    results = {"teacher_checkpoint": str(ckpt), "student_checkpoint": str(student_ckpt),
               "camera": {"height": h, "width": w, "max_range": max_range}, "teacher_collection": flown,
               "records": len(store), "data_bytes": sum(f.stat().st_size for f in (run_dir / "data").rglob("*.npy")),
               "autoencoder": ae_metrics, "distill": {"name": name, "history": history}, "eval": rows,
               "bar": bar, "timings_s": timings}
    (run_dir / "results.json").write_text(json.dumps(results, indent=2, default=str))
    return results


def init_from(student, path: Path) -> None:
    """Load a saved student's weights (and normaliser) into ``student``; fails where kind or shape differ."""
    from pafl.vision.student import load_student

    saved, meta = load_student(path)
    if meta.get("student", "mlp") != student.name or saved.spec() != student.spec():
        raise ValueError(f"student.init_checkpoint: {path} is a '{meta.get('student', 'mlp')}' student "
                         f"{saved.spec()}; this one is '{student.name}' {student.spec()}")
    student.load_state_dict(saved.state_dict())


def reuse_run(src: Path, run_dir: Path, enc_spec: dict[str, Any], h: int, w: int):
    """Copy ``src``'s frame store and autoencoder into ``run_dir``: ``(store, autoencoder, its metrics, the teacher
    collection's statistics)``."""
    import shutil

    from pafl.checkpoints import load_checkpoint
    from pafl.vision.autoencoder import build_encoder
    from pafl.vision.data import FrameStore

    shutil.copytree(src / "data", run_dir / "data")
    shutil.copytree(src / "autoencoder", run_dir / "autoencoder")
    ck = load_checkpoint(run_dir / "autoencoder" / "encoder.pt", map_location="cpu")
    if (ck["height"], ck["width"]) != (h, w) or ck["encoder"] != enc_spec:
        raise ValueError(f"student.from_run: {src}'s autoencoder is {ck['encoder']} on {ck['height']}x{ck['width']}; "
                         f"this experiment's: {enc_spec} on {h}x{w}")
    ae = build_encoder(ck["encoder"], h, w)
    ae.load_state_dict(ck["state_dict"])
    metrics_file, results = run_dir / "autoencoder" / "metrics.json", src / "results.json"
    metrics = json.loads(metrics_file.read_text()) if metrics_file.is_file() else {}
    flown = json.loads(results.read_text()).get("teacher_collection", {}) if results.is_file() else {}
    return FrameStore(run_dir / "data"), ae, metrics, flown


def evaluate_both(cfg, tcfg, teacher_ckpt: Path, student_ckpt: Path, run_dir: Path, progress: bool) -> list[dict]:
    """Teacher and student over the same evaluation starts; writes ``table.md`` (teacher row, then student)."""
    from pafl.eval.evaluate import evaluate, markdown_table
    from pafl.vision.student import student_policy_loader

    scfg = copy.deepcopy(cfg)
    scfg["eval"]["paper"] = student_paper(tcfg)
    t_rows = evaluate(tcfg, teacher_ckpt, run_dir / "eval" / "teacher", label="teacher", progress=progress)
    s_rows = evaluate(scfg, student_ckpt, run_dir / "eval" / "student", label="student", progress=progress,
                      policy_loader=student_policy_loader)
    rows = [r for pair in zip(t_rows, s_rows) for r in pair]
    (run_dir / "table.md").write_text(markdown_table(rows))
    return rows


def bank_validation_env(cfg: dict[str, Any]):
    """``(runs, seed) -> env`` for DAgger's validation on a drawn world: every case of the first
    ``ceil(runs / cases per layout)`` validation layouts (``world.splits.val``) once, with the camera attached."""
    from pafl.eval.flights import bank_env
    from pafl.eval.generalise import flight_config, heldout_bank
    from pafl.vision.data import attach_camera

    vcfg = flight_config(cfg, cfg["world"], 1, split="val")
    per_layout = max(1, len(heldout_bank(cfg["world"], count=1, split="val").cases))

    def make(runs: int, seed: int):
        count = min(int(cfg["world"]["splits"]["val"][1]), -(-int(runs) // per_layout))
        bank = heldout_bank(cfg["world"], count=count, split="val")
        env = bank_env(vcfg, bank, 1, seed_offset=int(seed) - int(cfg["seed"]))
        attach_camera(env, vcfg)
        return env

    return make


def evaluate_bank(cfg: dict[str, Any], tcfg: dict[str, Any], teacher_ckpt: Path, student_ckpt: Path,
                  run_dir: Path) -> list[dict[str, Any]]:
    """Teacher and student on every case of the validation layouts (``world.splits.val``), ``eval.runs_per_case``
    flights each, as ``pafl-generalise`` flies the test layouts; writes ``table.md`` (teacher row, then student).
    The test layouts are left to ``pafl-generalise``."""
    from dataclasses import asdict

    from pafl.dynamics import QuadParams
    from pafl.eval import generalise as gen
    from pafl.eval.evaluate import load_policy
    from pafl.eval.pmm import case_bounds
    from pafl.vision.student import student_policy_loader

    runs = int(cfg["eval"]["runs_per_case"])
    bank = gen.heldout_bank(cfg["world"], split="val")
    bounds = case_bounds(bank, QuadParams.from_dict(dict(cfg["quad"])))
    family = (cfg["world"].get("family") or {}).get("name", "drawn")
    rows = []
    for label, run_cfg, ckpt, loader in (("teacher", tcfg, teacher_ckpt, load_policy),
                                         ("student", {**cfg, "eval": {**cfg["eval"], "paper": student_paper(tcfg)}},
                                          student_ckpt, student_policy_loader)):
        fcfg = gen.flight_config(run_cfg, cfg["world"], runs, split="val")
        flights, cases = gen.fly_policy(fcfg, bank, ckpt, loader, runs)
        rows.append(asdict(gen.summarise(family, label, str(ckpt), bank, flights, cases, bounds)))
        gen.log(f"  {label} on {bank.count} validation layouts: {100 * rows[-1]['success_rate']:.1f} % of "
                f"{rows[-1]['flights']} flights")
    (run_dir / "table.md").write_text(gen.markdown(rows, split="validation",
                                                   source="`pafl-vision`'s final check (results.json)"))
    return rows


def bank_bar(rows: list[dict], min_success: float = 0.90, max_time_ratio: float = 0.10) -> list[dict]:
    """The student's bar on a drawn world's validation layouts: success >= ``min_success`` and mean flight time
    within ``max_time_ratio`` of the teacher's (issue "Perceive, don't memorise (2 of 2)")."""
    t, s = rows
    ratio = (s["time_mean_s"] / t["time_mean_s"] - 1.0) if s["time_mean_s"] and t["time_mean_s"] else None
    met = s["success_rate"] >= min_success and ratio is not None and abs(ratio) <= max_time_ratio
    return [{"world": s["family"], "case": f"all {s['layouts']} validation layouts",
             "student_success": s["success_rate"], "teacher_success": t["success_rate"],
             "time_ratio_minus_1": ratio, "met": bool(met)}]


def bar_check(rows: list[dict], min_success: float = 0.95, max_time_ratio: float = 0.10) -> list[dict]:
    """Per case: student success >= ``min_success`` and mean flight time within ``max_time_ratio`` of the teacher's."""
    out = []
    for t, s in zip(rows[0::2], rows[1::2]):
        ratio = (s["time_mean_s"] / t["time_mean_s"] - 1.0) if s["time_mean_s"] and t["time_mean_s"] else None
        met = s["success_rate"] >= min_success and ratio is not None and abs(ratio) <= max_time_ratio
        out.append({"world": s["world"], "case": s["case"], "student_success": s["success_rate"],
                    "time_ratio_minus_1": ratio, "met": bool(met)})
    return out
