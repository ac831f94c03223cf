"""The ``sppo`` command line: one entry point, one subcommand per job.

  sppo train TASK [--method METHOD] [--preset NAME] [--seeds 0-6] [--set key=value ...]   (methods: sppo list)
  sppo eval RUN        sppo render RUN --out rollout.mp4        sppo export RUN --out DIR
  sppo report RUN... --out DIR        sppo bench        sppo list

Bad input (unknown task/method/preset/key, out-of-range values, missing or corrupt runs) is reported as one line
on stderr with exit code 2.
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import json
import math
import os
import sys
import time


class UsageError(Exception):
    """Bad input from the user: reported as one line and exit code 2, never a traceback."""


ALIASES = {"lambda": "damping", "lam": "damping", "envs": "num_envs", "updates": "num_updates"}


def _version() -> str:
    from importlib import metadata

    try:
        return metadata.version("sppo-jax")
    except metadata.PackageNotFoundError:  # running from a source tree
        import sppo_jax

        return sppo_jax.__version__


def _parse_value(text: str):
    low = text.strip().lower()
    if low in ("none", "null"):
        return None
    if low in ("inf", "+inf", "infinity"):
        return math.inf
    if low in ("true", "false"):
        return low == "true"
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError):
        return text


def apply_overrides(base: dict, sets: list) -> dict:
    """``key=value`` overrides onto a TrainConfig dict; ``env.K`` / ``physics.K`` go into the nested overrides
    (`TrainConfig` validates the option names and values)."""
    from sppo_jax.config import TrainConfig

    fields = {f.name for f in dataclasses.fields(TrainConfig)}
    out = dict(base)
    for item in sets or []:
        key, eq, value = item.partition("=")
        key = key.strip()
        if not eq or not key:
            raise UsageError(f"--set expects key=value, got {item!r}")
        val = _parse_value(value)
        head, dot, rest = key.partition(".")
        if dot and head in ("env", "physics"):
            prev = out.get(head) or {}
            out[head] = {**(prev.as_dict() if hasattr(prev, "as_dict") else prev), rest: val}
            continue
        key = ALIASES.get(key, key)
        if key not in fields:
            raise UsageError(
                f"unknown override key {key!r}; valid keys: {', '.join(sorted(fields))} "
                "(and env.<option>, physics.<option>)"
            )
        out[key] = val
    return out


# `sppo list`'s line per method (docs/algorithm.md)
METHOD_DOCS = {
    "sppo": "Stackelberg PPO (default): the leader's implicit Stackelberg gradient, BodyGen's MoSAT networks",
    "bodygen": "BodyGen: one joint PPO over all stages, MoSAT transformer networks",
    "ppo-decoupled": "leader and follower PPO without the Stackelberg term (lambda = inf)",
    "transform2act": "Transform2Act: BodyGen's joint PPO with GNN networks and joint-specific MLP heads",
}
METHOD_DOCS.update(
    {
        "nge": "NGE: evolution of bodies (add/remove limb, perturb attributes); children inherit the parent's "
        "GNN controller, P bodies x E envs trained in one vmapped batch",
        "ess": "ESS: evolution of bodies, each candidate's GNN controller trained from scratch every generation "
        "(P bodies x E envs in one vmapped batch)",
    }
)


def _config_from_args(args, task: str, method: str, extra: dict | None = None):
    from experiments import presets
    from sppo_jax.config import ConfigError, TrainConfig

    try:
        base = presets.preset_overrides(args.preset)
    except KeyError as e:
        raise UsageError(str(e).strip("'\"")) from None
    d = {**base, **(extra or {}), "task": task, "method": method}
    d = apply_overrides(d, args.set)
    try:
        return TrainConfig(**d)
    except (TypeError, ConfigError) as e:
        raise UsageError(str(e)) from None


# ------------------------------------------------------------------------------------------------- commands


def cmd_list(args) -> int:
    import envs_mjx
    from experiments import presets

    print("tasks:")
    for name in envs_mjx.names():
        print(f"  {name}")
    described = presets.describe()
    width = max(map(len, [*described, *METHOD_DOCS])) + 1
    print("presets:")
    for name, doc in described.items():
        print(f"  {name:<{width}s} {doc}")
    print("methods:")
    for name, doc in METHOD_DOCS.items():
        print(f"  {name:<{width}s} {doc}")
    return 0


def cmd_train(args) -> int:
    from experiments import presets
    from experiments.run import parse_seeds, train_run
    from sppo_jax.config import ConfigError

    try:
        seeds = parse_seeds(args.seeds if args.seeds is not None else args.seed)
    except ConfigError as e:
        raise UsageError(str(e)) from None
    if args.preset in presets.EXPERIMENTS:
        if args.morph_prior is not None or args.morph_prior_seed is not None:
            raise UsageError("--morph-prior is for one run; the morph-prior experiment trains its own priors")
        return _train_experiment(args, seeds)
    if args.resume and (args.morph_prior is not None or args.morph_prior_seed is not None):
        raise UsageError("--morph-prior starts a new run; --resume continues one with its own parameters")
    cfg = _config_from_args(args, args.task, args.method, _prior_overrides(args))
    out = args.out or os.path.join("runs", f"{cfg.task}-{cfg.method}-{time.strftime('%Y%m%d-%H%M%S')}")
    if args.resume:
        out = args.resume
    if args.resume:
        print(f"sppo: resuming {out}")
    else:
        print(f"sppo: training {cfg.task} with {cfg.method} ({args.preset} preset, seeds {seeds}) -> {out}")
    if args.time_limit is not None and not args.time_limit > 0:
        raise UsageError(f"--time-limit must be > 0 minutes (got {args.time_limit})")
    limit = args.time_limit * 60.0 if args.time_limit else None
    summary = train_run(
        cfg,
        out,
        seeds=seeds,
        resume=bool(args.resume),
        force=args.force,
        checkpoint_every=args.checkpoint_every,
        devices=args.devices,
        time_limit_s=limit,
    )
    print(
        json.dumps(
            {
                k: summary[k]
                for k in ("updates", "wall_clock_s", "jit_s", "transitions_per_s", "final_eval_return", "stopped_early")
                if k in summary
            },
            default=str,
        )
    )
    return 0


def _prior_overrides(args) -> dict:
    """The config fields of ``--morph-prior RUN`` and ``--morph-prior-seed N`` (docs/cli.md, morphology priors)."""
    out = {"morph_prior": args.morph_prior} if args.morph_prior is not None else {}
    if args.morph_prior_seed is not None:
        out["morph_prior_seed"] = args.morph_prior_seed
    return out


def _train_experiment(args, seeds) -> int:
    from experiments import presets
    from experiments.run import train_run

    desc = presets.EXPERIMENTS[args.preset][0]
    runs = presets.expand(args.preset, args.task)
    base_preset = args.base
    out_root = args.out or os.path.join("runs", f"{args.preset}-{time.strftime('%Y%m%d-%H%M%S')}")
    if args.preset in presets.SEVEN_SEEDS and args.seeds is None:
        seeds = list(range(7))
    print(f"sppo: experiment {args.preset}: {desc} ({len(runs)} runs, base preset {base_preset}) -> {out_root}")
    sub = argparse.Namespace(**{**vars(args), "preset": base_preset})
    configs = [
        (_config_from_args(sub, task, method, presets.prior_in(extra, out_root)), run_tag(task, method, extra))
        for task, method, extra in runs
    ]
    for cfg, tag in configs:  # every run's config is valid before the first one trains
        train_run(
            cfg,
            os.path.join(out_root, tag),
            seeds=seeds,
            force=args.force,
            checkpoint_every=args.checkpoint_every,
            devices=args.devices,
        )
    return 0


def run_tag(task: str, method: str, extra: dict) -> str:
    """An experiment run's directory name: ``<task>-<method>-<override>=<value>...``."""
    items = sorted(_flatten(extra).items())
    tag = "-".join([task, method] + [f"{k}={'-'.join(map(str, v)) if isinstance(v, tuple) else v}" for k, v in items])
    return tag.replace("/", "_")


def _flatten(d, prefix=""):
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flatten(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


def _load_run(path):
    from experiments.run import load_run

    return load_run(path)


def _engine(trainer) -> dict:
    """The engine options that set a run's physics (integrator, solver and line-search iterations)."""
    from experiments.presets import ENGINE_OPTIONS

    return {k: getattr(trainer.env.template.physics, k) for k in ENGINE_OPTIONS}


def cmd_eval(args) -> int:
    import jax
    import numpy as np

    from envs_mjx.types import ATTRIBUTE, CONTROL, SKELETON
    from experiments.presets import physics_of
    from experiments.run import seed_keys
    from sppo_jax.train import make_train

    if args.physics is not None:
        try:
            physics_of(args.physics)
        except KeyError as e:
            raise UsageError(str(e).strip("'\"")) from None
    trainer, state, seeds, meta = _load_run(args.run)
    if args.physics is not None:  # the same learner in other physics: a fresh Trainer (evaluation resets the envs)
        trainer = make_train(trainer.config.replace(physics=physics_of(args.physics, trainer.config.physics)))
    if args.episodes:
        trainer = dataclasses.replace(trainer, config=trainer.config.replace(eval_envs=args.episodes))
    keys = seed_keys(seeds, 10_000)
    # which stages act deterministically (all: the paper's evaluation, or all but the sampled ones), and the words
    det, how = {
        "none": (True, ""),
        "design": ((CONTROL,), " (sampled designs, mean controls)"),
        "control": ((SKELETON, ATTRIBUTE), " (deterministic design, sampled controls)"),
        "all": (False, " (sampled designs and controls)"),
    }[args.sample]
    if args.disturb:
        return _eval_disturb(args, trainer, state, seeds, keys, det, meta)
    evaluate = trainer.jit_evaluate_seeds if det is True else trainer.jit_evaluate_seeds_with(det)
    ev = jax.device_get(evaluate(state, keys))
    out = {
        "run": args.run,
        "task": trainer.config.task,
        "method": trainer.config.method,
        "update": int(np.asarray(state.update)[0]),
        "episodes_per_seed": trainer.config.eval_envs,
        "sampled": args.sample,
        "physics": _engine(trainer),
        "trained_physics": meta["config"].get("physics") or {},
        "seeds": seeds,
        **{k: [float(x) for x in np.asarray(v)] for k, v in ev.items()},
    }
    r = np.asarray(ev["eval/episode_return"])
    if args.physics is not None:
        how += f" in {args.physics} physics"
    print(
        f"{trainer.config.task}/{trainer.config.method} update {out['update']}: eval return{how} "
        f"{np.nanmean(r):.2f} +- {np.nanstd(r):.2f} over seeds {seeds}; per seed " + ", ".join(f"{x:.2f}" for x in r)
    )
    name = (
        "eval"
        + ("" if args.sample == "none" else f"_sampled_{args.sample}")
        + ("" if args.physics is None else f"_physics_{args.physics}")
        + ".json"
    )
    with open(os.path.join(args.run, name), "w") as f:
        json.dump(out, f, indent=2)
    return 0


# `sppo eval --disturb KIND=LEVELS`: the task option each kind sets, as a function of one level
# (docs/environments.md, payload and disturbances; docs/cli.md, sppo eval --disturb)
DISTURBANCES = {
    "force": lambda x: {"disturb_force": x},
    "friction": lambda x: {"friction_noise": x},
    "payload": lambda x: {"payload_mass": (x, x)},
}
DISTURB_FILE = "eval_disturb.json"


def parse_disturb(items: list) -> list:
    """``["force=2,4,6", "payload=0.2"]`` -> [(kind, level), ...] in order; a bad kind, level or value (the task
    option's own check) is a one-line `UsageError`."""
    from sppo_jax.config import ConfigError, EnvOverrides

    out = []
    for item in items:
        kind, eq, levels = item.partition("=")
        kind = kind.strip()
        if not eq or kind not in DISTURBANCES:
            raise UsageError(f"--disturb expects KIND=LEVEL[,LEVEL...] with KIND one of {', '.join(DISTURBANCES)}")
        for text in levels.split(","):
            try:
                level = float(text)
                EnvOverrides(**DISTURBANCES[kind](level))
            except ValueError as e:  # float() or the option's ConfigError
                msg = str(e) if isinstance(e, ConfigError) else f"not a number: {text!r}"
                raise UsageError(f"--disturb {kind}: {msg}") from None
            out.append((kind, level))
    return out


def _eval_disturb(args, trainer, state, seeds, keys, det, meta) -> int:
    """Evaluate the run under each disturbance level (`parse_disturb`): its own task settings plus the level's
    option, one evaluation program per level; merges one entry per level and seed into ``RUN/eval_disturb.json``
    (a new evaluation of a level and seed replaces the old)."""
    import jax
    import numpy as np

    from sppo_jax.train import make_train

    levels = parse_disturb(args.disturb)
    path = os.path.join(args.run, DISTURB_FILE)
    old = []
    if os.path.exists(path):
        with open(path) as f:
            old = json.load(f).get("entries", [])
    new = []
    for kind, level in levels:
        cfg = trainer.config
        tr = make_train(cfg.replace(env={**cfg.env.as_dict(), **DISTURBANCES[kind](level)}))
        evaluate = tr.jit_evaluate_seeds if det is True else tr.jit_evaluate_seeds_with(det)
        ev = {k: np.asarray(v) for k, v in jax.device_get(evaluate(state, keys)).items()}
        for i, seed in enumerate(seeds):
            new.append(
                {
                    "kind": kind,
                    "level": level,
                    "seed": seed,
                    "update": int(np.asarray(state.update)[i]),
                    "episodes": cfg.eval_envs,
                    "sampled": args.sample,
                    "physics": _engine(tr),
                    **{k: float(v[i]) for k, v in ev.items()},
                }
            )
        r = ev.get("eval/return_forward", ev["eval/episode_return"])
        print(f"{cfg.task}/{cfg.method} {kind}={level:g}: forward return {np.nanmean(r):.2f} +- {np.nanstd(r):.2f}")
    done = {(e["kind"], e["level"], e["seed"]) for e in new}
    entries = [e for e in old if (e["kind"], e["level"], e["seed"]) not in done] + new
    out = {"run": args.run, "task": trainer.config.task, "method": trainer.config.method, "entries": entries}
    with open(path, "w") as f:
        json.dump(out, f, indent=2)
    return 0


def _best_seed(trainer, state, seeds):
    """(index, return) of the seed whose deterministic evaluation returns most."""
    import jax
    import numpy as np

    from experiments.run import seed_keys

    ev = jax.device_get(trainer.jit_evaluate_seeds(state, seed_keys(seeds, 20_000)))
    r = np.nan_to_num(np.asarray(ev["eval/episode_return"]), nan=-np.inf)
    i = int(np.argmax(r))
    return i, float(r[i])


def cmd_export(args) -> int:
    import jax
    import mujoco

    import morphologies as M
    from envs_mjx import render
    from experiments.run import design_json, seed_state

    trainer, state, seeds, meta = _load_run(args.run)
    i, ret = _best_seed(trainer, state, seeds)
    morph = jax.device_get(trainer.jit_design(seed_state(state, i), jax.random.PRNGKey(seeds[i])))
    os.makedirs(args.out, exist_ok=True)
    xml = M.to_mjcf(trainer.env.template, morph)
    mujoco.MjModel.from_xml_string(xml)  # it must compile
    paths = {k: os.path.join(args.out, f"design.{k}") for k in ("xml", "json", "png")}
    with open(paths["xml"], "w") as f:
        f.write(xml)
    d = design_json(trainer.env.template, morph)
    d.update({"seed": seeds[i], "eval_return": ret, "run": args.run})
    with open(paths["json"], "w") as f:
        json.dump(d, f, indent=2)
    render.render_design_png(trainer.env, morph, paths["png"], width=args.width, height=args.height)
    print(
        f"exported the design of seed {seeds[i]} (eval return {ret:.2f}, {d['num_bodies']} bodies): "
        + ", ".join(paths.values())
    )
    return 0


def cmd_render(args) -> int:
    import jax
    import numpy as np

    from envs_mjx import render
    from experiments.run import seed_state

    trainer, state, seeds, meta = _load_run(args.run)
    i = seeds.index(args.seed) if args.seed is not None else _best_seed(trainer, state, seeds)[0]
    episode = trainer.jit_episode(seed_state(state, i), jax.random.PRNGKey(seeds[i]), True)
    morphs, qpos, rew, stage, done = jax.device_get(episode)
    ctrl = np.flatnonzero(np.asarray(stage) == 2)
    if ctrl.size == 0:
        raise UsageError("the episode has no control steps to render")
    end = np.flatnonzero(np.asarray(done))
    last = int(end[0]) if end.size else len(stage) - 1
    frames = ctrl[ctrl <= last]
    if args.steps:
        frames = frames[: args.steps]
    morph = jax.tree.map(lambda x: x[frames[0]], morphs)
    n = render.render_rollout(
        trainer.env, morph, np.asarray(qpos)[frames], args.out, width=args.width, height=args.height
    )
    print(f"rendered {n} frames of seed {seeds[i]} (return {float(np.asarray(rew)[frames].sum()):.2f}) -> {args.out}")
    return 0


def cmd_report(args) -> int:
    from experiments import report

    out = report.make_report(args.runs, args.out, note=args.note)
    print(f"report: {out['markdown']}, {out['json']}, {len(out['plots'])} plot(s)")
    return 0


def cmd_split(args) -> int:
    from experiments.run import split_run

    out = args.out or os.path.dirname(os.path.abspath(args.run))
    for d in split_run(args.run, out, force=args.force):
        print(f"split: {d} (continue it with `sppo train --resume {d}`)")
    return 0


def _positive_float(text: str) -> float:
    """argparse type: a float > 0, else a one-line usage error."""
    try:
        x = float(text)
    except ValueError:
        x = float("nan")
    if not x > 0:
        raise argparse.ArgumentTypeError(f"expected a number > 0, got {text!r}")
    return x


def _int_at_least(low: int):
    """argparse type: an integer >= ``low``, else a one-line usage error."""

    def parse(text: str) -> int:
        if not text.strip().isdigit() or int(text) < low:
            raise argparse.ArgumentTypeError(f"expected an integer >= {low}, got {text!r}")
        return int(text)

    return parse


def _bench_inputs(paths, flag: str) -> dict:
    """{file name: parsed JSON} of bench result files named on the command line (``flag`` for the error)."""
    out = {}
    for path in paths or []:
        try:
            with open(path) as fh:
                out[os.path.basename(path)] = json.load(fh)
        except (OSError, json.JSONDecodeError) as e:
            raise UsageError(f"{flag}: cannot read {path} ({e})") from None
    return out


def cmd_bench(args) -> int:
    from experiments import bench

    compiled = _bench_inputs(args.compile_times, "--compile-times")
    for path in args.compile_times or []:
        c = compiled[os.path.basename(path)]
        if not (isinstance(c, dict) and c.get("compile_only")):
            raise UsageError(f"--compile-times: {path} is not the output of `sppo bench --compile-only`")
    if compiled and args.compile_only:
        raise UsageError("--compile-times and --compile-only exclude each other")
    if args.merge:
        if compiled or args.compile_only or args.set:
            raise UsageError("--merge measures nothing: it excludes --compile-only, --compile-times and --set")
        merged = _bench_inputs(args.merge, "--merge")
        if len(merged) < len(args.merge):
            raise UsageError("--merge: two files share a name; their provenance would be ambiguous")
        args.merge = merged
        try:
            return bench.main(args)
        except ValueError as e:
            raise UsageError(f"--merge: {e}") from None
    if args.set:
        from sppo_jax.config import ConfigError

        apply_overrides({}, args.set)  # before anything is compiled: a bad key or value is a one-line error
        try:
            bench.check_sets(args.task, args.set)
        except (TypeError, ConfigError) as e:
            raise UsageError(f"--set: {e}") from None
    return bench.main(args, compiled)


# ------------------------------------------------------------------------------------------------- parser


def _add_train(sub, presets) -> None:
    """`sppo train`: task, method, preset, seeds and overrides; run directory, resume, checkpoints,
    devices and time limit."""
    p = sub.add_parser("train", help="train a policy (a run directory with metrics, checkpoints, designs)")
    p.add_argument("task", nargs="?", default="crawler", help="task name (see `sppo list`); default crawler")
    p.add_argument("--method", default="sppo", help="sppo (default), bodygen, ppo-decoupled, transform2act, nge or ess")
    p.add_argument(
        "--preset",
        default="smoke",
        help=f"settings preset ({', '.join(presets.PRESETS)}) or a paper experiment "
        f"({', '.join(presets.EXPERIMENTS)}); default smoke",
    )
    p.add_argument("--base", default="paper", help="batch preset an experiment preset runs with (default paper)")
    p.add_argument("--seed", type=int, default=None, help="one seed (default 0)")
    p.add_argument("--seeds", default=None, help="several seeds trained vmapped in one process: 0-6 or 0,2,5")
    p.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        help="override a config value (e.g. --set lambda=10 --set clip=0.4 --set env.max_control_steps=200)",
    )
    p.add_argument("--out", default=None, help="run directory (default runs/<task>-<method>-<time>)")
    p.add_argument("--resume", default=None, metavar="RUN", help="continue the run in this directory")
    p.add_argument(
        "--morph-prior",
        default=None,
        metavar="RUN",
        help="start the leader networks and design critics from this run's (a morphology prior; control, "
        "normalisers and optimisers fresh)",
    )
    p.add_argument(
        "--morph-prior-seed", type=int, default=None, metavar="N", help="the prior run's seed (default: its best)"
    )
    p.add_argument("--force", action="store_true", help="overwrite an existing run directory")
    p.add_argument("--checkpoint-every", type=int, default=10, help="updates between checkpoints (default 10)")
    p.add_argument(
        "--devices", type=int, default=None, help="split the env batch over this many devices (default: all visible)"
    )
    p.add_argument(
        "--time-limit",
        type=float,
        default=None,
        metavar="MINUTES",
        help="stop (checkpointed, resumable) before a chunk would end past this many minutes",
    )
    p.set_defaults(func=cmd_train)


def _add_eval(sub) -> None:
    """`sppo eval`: a run's latest checkpoint, deterministic or with sampled stages, in its own or another
    preset's physics."""
    p = sub.add_parser("eval", help="evaluate a run's latest checkpoint with deterministic actions")
    p.add_argument("run")
    p.add_argument("--episodes", type=int, default=0, help="episodes per seed (default: the run's eval_envs)")
    p.add_argument(
        "--sample",
        choices=("none", "design", "control", "all"),
        default="none",
        help="stages that sample their actions instead of acting deterministically: the leader's design "
        "actions, the follower's controls, or all (as in training); written to "
        "eval_sampled_<what>.json (default none: the paper's deterministic evaluation, eval.json)",
    )
    p.add_argument(
        "--physics",
        default=None,
        metavar="PRESET",
        help="evaluate in another preset's engine (paper: the template's own, RK4 as the reference; "
        "fast or smoke: Euler, 4 solver iterations; the run's other physics overrides stay), e.g. a "
        "policy trained with fast physics in the faithful one; adds _physics_<PRESET> to the file name",
    )
    p.add_argument(
        "--disturb",
        action="append",
        metavar="KIND=LEVELS",
        help="evaluate under disturbances, one level after another: force=2,4,6 (newtons on the root every "
        "control step), friction=0.3,0.5,0.7 (friction x U(1-X, 1+X) per episode), payload=0.2,0.4,0.6 (kg on "
        "the root); writes eval_disturb.json (one entry per level and seed), which sppo report tabulates",
    )
    p.set_defaults(func=cmd_eval)


def _add_export_render(sub) -> None:
    """`sppo export` (the best seed's design) and `sppo render` (an episode to MP4)."""
    p = sub.add_parser("export", help="export the best seed's design: MJCF, JSON and a PNG picture")
    p.add_argument("run")
    p.add_argument("--out", required=True)
    p.add_argument("--width", type=int, default=800)
    p.add_argument("--height", type=int, default=600)
    p.set_defaults(func=cmd_export)

    p = sub.add_parser("render", help="render a deterministic episode of a run to MP4")
    p.add_argument("run")
    p.add_argument("--out", default="rollout.mp4")
    p.add_argument("--seed", type=int, default=None, help="which seed (default: the best)")
    p.add_argument("--steps", type=int, default=0, help="render at most this many control steps")
    p.add_argument("--width", type=int, default=640)
    p.add_argument("--height", type=int, default=480)
    p.set_defaults(func=cmd_render)


def _add_report_split(sub) -> None:
    """`sppo report` (curves and tables of runs) and `sppo split` (one run per seed)."""
    p = sub.add_parser("report", help="learning curves and a results table (paper layout) of one or more runs")
    p.add_argument("runs", nargs="+")
    p.add_argument("--out", required=True)
    p.add_argument(
        "--note", default=None, help="a provenance line written into every table (e.g. how far the runs got)"
    )
    p.set_defaults(func=cmd_report)

    p = sub.add_parser(
        "split",
        help="split a multi-seed run into one run directory per seed (to continue the "
        "seeds one at a time where they do not fit in memory together)",
    )
    p.add_argument("run")
    p.add_argument("--out", default=None, help="where the <run>-seed<N> directories go (default: beside the run)")
    p.add_argument("--force", action="store_true", help="overwrite existing split directories")
    p.set_defaults(func=cmd_split)


def build_parser() -> argparse.ArgumentParser:
    """The ``sppo`` parser: one subcommand per job."""
    from experiments import presets

    parser = argparse.ArgumentParser(
        prog="sppo", description="Stackelberg PPO for morphology-control co-design (JAX + MuJoCo MJX)."
    )
    parser.add_argument("--version", action="version", version=f"sppo-jax {_version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    _add_train(sub, presets)
    _add_eval(sub)
    _add_export_render(sub)
    _add_report_split(sub)

    p = sub.add_parser("bench", help="measure physics / rollout / training throughput on this device")
    p.add_argument("--task", default="crawler")
    p.add_argument("--num-envs", type=int, nargs="+", default=None)
    p.add_argument(
        "--out",
        default=os.path.join("runs", "bench"),
        help="folder for bench.json and bench.md (default runs/bench), or a .json file name",
    )
    p.add_argument("--quick", action="store_true", help="small sizes (CPU smoke check)")
    p.add_argument(
        "--parts",
        default=None,
        help="comma-separated subset of cost,physics,rollout,train,seeds,paper,reference,big (default: all but "
        "cost, in this order); results are saved after each part. cost: the learning phase's bytes, FLOPs and "
        "kernels per update from its compiled HLO, on any device (no GPU needed)",
    )
    p.add_argument("--methods", default=None, help="methods of the train, big and cost parts (default sppo,bodygen)")
    p.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        help="override a config value of every part, as `sppo train --set` (e.g. --set node_buckets=none)",
    )
    p.add_argument(
        "--cg-iterations",
        type=_positive_float,
        default=None,
        help="CG steps per leader minibatch in the cost part's model (default 9, the H100 crawler bench's mean)",
    )
    p.add_argument(
        "--real-nodes",
        type=_int_at_least(1),
        default=None,
        help="the cost part's mean real nodes per state in every minibatch, which picks the node bucket "
        "(default: every slot real)",
    )
    p.add_argument(
        "--leader-episodes",
        type=_int_at_least(0),
        default=None,
        help="the cost part's valid episodes in the leader batch, which fill its minibatches in order and pick the "
        "episode bucket (leader_episode_buckets; default: the batch's capacity, every minibatch full)",
    )
    p.add_argument(
        "--compile-only",
        action="store_true",
        help="only compile each part's programs and write their compile seconds (fills the persistent "
        "compilation cache, JAX_COMPILATION_CACHE_DIR, for a later timed bench)",
    )
    p.add_argument(
        "--compile-times",
        nargs="+",
        default=None,
        metavar="JSON",
        help="outputs of `--compile-only` benches on this machine: their cold compile times replace "
        "this process's (cache-loaded) JIT times in bench.json",
    )
    p.add_argument(
        "--merge",
        nargs="+",
        default=None,
        metavar="JSON",
        help="measure nothing: merge timed bench.json files of one machine (e.g. the parts of a bench "
        "split over several GPU commands, in the order run) into --out, recomputing the summary",
    )
    p.set_defaults(func=cmd_bench)

    p = sub.add_parser("list", help="list the registered tasks, presets and paper experiments")
    p.set_defaults(func=cmd_list)
    return parser


def main(argv: list[str] | None = None) -> int:
    import sppo_jax

    sppo_jax.configure()  # before anything imports jax or mujoco
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    from experiments.rundir import RunError
    from sppo_jax.checkpoint import CheckpointError
    from sppo_jax.config import ConfigError

    try:
        return int(args.func(args) or 0)
    except (UsageError, ConfigError, RunError, CheckpointError) as e:
        print(f"sppo: error: {e}", file=sys.stderr)
        return 2
    except KeyError as e:  # unknown task / option names raised by the libraries ("unknown ..." messages)
        msg = str(e.args[0]) if e.args else ""
        if not msg.startswith("unknown "):
            raise  # a missing key anywhere else is a bug: show the traceback, not a one-line "usage" error
        print(f"sppo: error: {msg}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("sppo: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
