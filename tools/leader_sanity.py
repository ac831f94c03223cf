"""Train each batch layout on the known-optimum task and record whether its leader finds the best design.

    python tools/leader_sanity.py --modes reference lagged lagged-is --lagged-envs 64 512 --updates 30 \
        --seeds 0-1 --out runs/leader_sanity
    python tools/leader_sanity.py --modes reference --updates 15 --seeds 0-2 --set compute_dtype=bfloat16

``--method`` trains another joint method (bodygen, transform2act) on the same batch; ``--set KEY=VALUE`` overrides
config values as `sppo train --set` does (an A/B of a switch, e.g. bf16 activations, against the default).

For every layout: the deterministic design's parameter u after every update (the optimum is u = 0, return
L_max / 2; envs_mjx.tasks), the deterministic return, and the leader diagnostics (age, age/advantage correlation,
approx-KL). Writes <out>.json (per update, per seed) and <out>.md (the summary table of docs/batch-layouts.md).
The batch settings are `experiments.presets` "sanity" (reference sampler) and its lagged counterparts with the
same number of transitions per update.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time

import numpy as np

TOL = 0.15  # |u| within this counts as "at the optimum" (return >= 97.7% of the best)
KEYS = (
    "leader/age_mean",
    "leader/age_max",
    "leader/age_adv_corr",
    "leader/episodes",
    "update/leader_approx_kl",
    "leader/is_weight_mean",
    "train/episode_return",
    "train/valid_transitions",
)


def layout_config(mode: str, lagged_envs: int = 64, method: str = "sppo", sets: tuple = ()):
    """The sanity preset; for the lagged layouts the same transitions per update as ``lagged_envs`` envs x
    min_batch_size / lagged_envs steps (512 envs x 1 step: designs reach the leader up to 26 updates late, as a
    1006-step crawler episode does at the GPU layout's 2048 x 25); ``method`` and the ``sets`` overrides
    (``key=value`` strings, as `sppo train --set`) on top."""
    from experiments import presets
    from experiments.cli import apply_overrides
    from sppo_jax.config import TrainConfig

    ov = presets.preset_overrides("sanity")
    if mode != "reference":
        ov = {**ov, "episode_mode": mode, "num_envs": lagged_envs, "unroll_length": ov["min_batch_size"] // lagged_envs}
    return TrainConfig(**apply_overrides({**ov, "task": "known-optimum", "method": method}, list(sets)))


def run(
    mode: str,
    updates: int,
    seeds: list,
    lagged_envs: int = 64,
    log=lambda s: print(s, flush=True),
    method: str = "sppo",
    sets: tuple = (),
) -> dict:
    import jax

    from sppo_jax.train import make_train

    tr = make_train(layout_config(mode, lagged_envs, method, sets))
    mode = mode if mode == "reference" else f"{mode} ({lagged_envs} x {tr.config.unroll_length})"
    mode = " ".join([mode] + ([method] if method != "sppo" else []) + list(sets))
    st = tr.init_seeds(jax.vmap(jax.random.PRNGKey)(np.asarray(seeds)))
    design = jax.jit(jax.vmap(tr.design, in_axes=(0, None)))
    evaluate = tr.jit_evaluate_seeds

    def probe(st, u):
        morph = design(st, jax.random.PRNGKey(0))
        ev = evaluate(st, jax.vmap(jax.random.PRNGKey)(np.asarray(seeds) + 1000 + u))
        return (
            np.sin(np.asarray(morph.theta)[:, 1, 3] * np.pi / 2).tolist(),
            np.asarray(ev["eval/episode_return"]).tolist(),
        )

    u0, r0 = probe(st, 0)
    rows = [{"update": 0, "u": u0, "eval_return": r0}]
    t0 = time.time()
    for k in range(1, updates + 1):
        st, m = tr.jit_train_chunk_seeds(st)
        m = jax.device_get(m)
        u, r = probe(st, k)
        rows.append(
            {
                "update": k,
                "u": u,
                "eval_return": r,
                **{key: [float(x) for x in np.asarray(m[key])[:, -1]] for key in KEYS if key in m},
            }
        )
        if k % 5 == 0 or k == updates:
            log(
                f"[{mode}] update {k}/{updates} ({time.time() - t0:.0f} s): u {np.round(u, 3).tolist()}, "
                f"eval return {np.round(r, 2).tolist()}"
            )
    return {"mode": mode, "seeds": seeds, "config": tr.config.to_dict(), "wall_s": time.time() - t0, "rows": rows}


def summarise(result: dict) -> dict:
    u = np.asarray([r["u"] for r in result["rows"]])  # [updates + 1, seeds]
    at = np.abs(u) <= TOL
    first = [int(np.argmax(at[:, s])) if at[:, s].any() else None for s in range(u.shape[1])]
    last = u[-10:]
    stay = [bool(at[-10:, s].all()) for s in range(u.shape[1])]
    none = [np.nan] * u.shape[1]  # a method without the leader batch's metrics (bodygen, transform2act)
    episodes = np.asarray([r.get("leader/episodes", none) for r in result["rows"][1:]])  # [updates, seeds]
    age = np.asarray([r.get("leader/age_mean", none) for r in result["rows"][1:]])
    corr = np.asarray([r.get("leader/age_adv_corr", none) for r in result["rows"][1:]])
    return {
        "mode": result["mode"],
        "first_update_at_optimum": first,
        "stays_last_10": stay,
        "u_last10_mean": np.mean(last, axis=0).round(3).tolist(),
        "u_last10_absmax": np.max(np.abs(last), axis=0).round(3).tolist(),
        "eval_return_last10": np.mean([r["eval_return"] for r in result["rows"][-10:]], axis=0).round(2).tolist(),
        "updates_with_leader_data": np.sum(episodes > 0, axis=0).tolist(),
        "leader_episodes": np.nansum(episodes, axis=0).astype(int).tolist(),
        "age_mean": float(np.nanmean(age)),
        "age_adv_corr": float(np.nanmean(corr)) if np.isfinite(corr).any() else None,
        "wall_s": round(result["wall_s"], 1),
    }


def markdown(summaries: list, meta: dict) -> str:
    lines = [
        f"# Leader sanity: the known-optimum task ({meta['host']}, {meta['updates']} updates, seeds {meta['seeds']})",
        "",
        f"Optimum u = 0 (return {meta['best_return']:.1f}); initial u = {meta['u0']:+.3f}. "
        f'"At the optimum": |u| <= {TOL} for the deterministic design.',
        "",
        "| layout | first update at the optimum (per seed) | stays there, last 10 | u, last 10 (mean) | "
        "eval return, last 10 | updates with leader data | episodes to the leader | mean leader age | "
        "age/advantage corr. |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for s in summaries:
        corr = "n/a" if s["age_adv_corr"] is None else f"{s['age_adv_corr']:+.2f}"
        lines.append(
            f"| {s['mode']} | {s['first_update_at_optimum']} | {s['stays_last_10']} | {s['u_last10_mean']} "
            f"| {s['eval_return_last10']} | {s['updates_with_leader_data']} | {s['leader_episodes']} "
            f"| {s['age_mean']:.2f} | {corr} |"
        )
    return "\n".join(lines) + "\n"


def main(argv=None):
    import sppo_jax

    sppo_jax.configure()
    import envs_mjx
    from envs_mjx import tasks
    from experiments.run import parse_seeds

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--modes", nargs="+", default=["reference", "lagged", "lagged-is"])
    p.add_argument("--updates", type=int, default=40)
    p.add_argument("--seeds", default="0-2")
    p.add_argument(
        "--lagged-envs",
        type=int,
        nargs="+",
        default=[64],
        help="envs of the lagged layouts (each at the same transitions per update)",
    )
    p.add_argument(
        "--merge",
        nargs="+",
        default=None,
        metavar="JSON",
        help="train nothing: join the runs of earlier outputs (same updates and seeds) into --out",
    )
    p.add_argument(
        "--out",
        default="runs/leader_sanity",
        help="<out>.json|md (default runs/leader_sanity; experiments/results/leader_sanity is the curated copy)",
    )
    p.add_argument("--method", default="sppo", help="sppo (default), bodygen, ppo-decoupled or transform2act")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a config value")
    a = p.parse_args(argv)
    seeds = parse_seeds(a.seeds)
    if a.merge:
        results = [r for path in a.merge for r in json.load(open(path))["runs"]]
        a.updates, seeds = len(results[0]["rows"]) - 1, results[0]["seeds"]
    else:
        results = [
            run(m, a.updates, seeds, n, method=a.method, sets=tuple(a.set))
            for m in a.modes
            for n in (a.lagged_envs if m != "reference" else [64])
        ]
    env = envs_mjx.make("known-optimum")
    meta = {
        "host": f"{platform.machine()} CPU, {platform.python_version()}",
        "updates": a.updates,
        "seeds": seeds,
        "best_return": float(tasks.optimum_return(env.config, 0.0)),
        "u0": float(np.sin(env.template.theta0[1, 3] * np.pi / 2)),
    }
    summaries = [summarise(r) for r in results]
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out + ".json", "w") as f:
        json.dump({"meta": meta, "summaries": summaries, "runs": results}, f, indent=1)
    with open(a.out + ".md", "w") as f:
        f.write(markdown(summaries, meta))
    print(markdown(summaries, meta))


if __name__ == "__main__":
    main()
