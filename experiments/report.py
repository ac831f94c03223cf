"""`sppo report`: learning curves (PNG) and a results table in the paper's layout (mean +- std over seeds), with
the paper's numbers beside ours, as Markdown and JSON. Three steps: aggregate the runs' metrics per task and
method, draw the plots, write the tables."""

from __future__ import annotations

import dataclasses
import json
import math
import os
from collections import defaultdict

import numpy as np

from experiments.run import load_design
from experiments.rundir import RunDir, RunError, call_devices

# the paper's Table 1 (mean, std over 7 seeds; the paper, Table 1)
PAPER = {
    "crawler": {"sppo": (11047.90, 126.20), "bodygen": (9098.72, 558.26)},
    "cheetah": {"sppo": (13514.94, None), "bodygen": (11575.87, None)},
    "swimmer": {"sppo": (1334.98, None), "bodygen": (1302.64, None)},
    "walker-hard": {"sppo": (13612.32, None), "bodygen": (11645.89, None)},
    "glider-hard": {"sppo": (12414.50, None), "bodygen": (11049.95, None)},
    "terraincrosser": {"sppo": (4488.07, None), "bodygen": (4103.25, None)},
    "pusher": {"sppo": (3462.77, None), "bodygen": (2779.95, None)},
    "stepper": {"sppo": (7215.20, 449.02), "bodygen": (4685.94, 845.23)},
    "stepper-hard": {"sppo": (6003.59, None), "bodygen": (4685.41, None)},
}
THRESHOLDS = {"crawler": 9000.0, "stepper": 4500.0}
# Transform2Act's rows of the paper's Table 1 (mean, std over 7 seeds; the paper, Table 1), beside BodyGen's
PAPER_TRANSFORM2ACT = {
    "crawler": (3950.80, 268.43),
    "cheetah": (8297.90, 825.02),
    "swimmer": (737.90, 21.04),
    "walker-hard": (4420.63, 267.48),
    "glider-hard": (6120.62, 1086.62),
    "terraincrosser": (2364.63, 473.80),
    "pusher": (1015.28, 247.09),
    "stepper": (2325.69, 664.00),
    "stepper-hard": (1192.39, 544.20),
}
for _task, _row in PAPER_TRANSFORM2ACT.items():
    PAPER[_task]["transform2act"] = _row
PAPER_METHODS = ("sppo", "bodygen", "transform2act")  # the paper columns of results.md
# the evolutionary baselines' rows of the paper's Table 1 (mean, std over 7 seeds; the paper, Table 1): NGE and ESS
PAPER_EVOLUTION = {
    "nge": {
        "crawler": (1482.45, 524.97),
        "cheetah": (2534.76, 428.68),
        "swimmer": (384.45, 112.03),
        "walker-hard": (1504.55, 553.15),
        "glider-hard": (2081.25, 348.17),
        "terraincrosser": (827.15, 427.21),
        "pusher": (551.57, 120.65),
        "stepper": (870.56, 215.45),
        "stepper-hard": (509.12, 207.01),
    },
    "ess": {
        "crawler": (631.67, 122.41),
        "cheetah": (671.67, 134.65),
        "swimmer": (190.62, 37.84),
        "walker-hard": (636.03, 125.74),
        "glider-hard": (541.55, 107.56),
        "terraincrosser": (426.81, 168.30),
        "pusher": (243.14, 95.93),
        "stepper": (351.02, 136.28),
        "stepper-hard": (392.54, 151.83),
    },
}
for _method, _rows in PAPER_EVOLUTION.items():
    for _task, _row in _rows.items():
        PAPER[_task][_method] = _row
PAPER_METHODS = PAPER_METHODS + tuple(PAPER_EVOLUTION)

# the paper's Table control-effort (appendix, power constraint): per control-cost weight w of the reward and method,
# (mean, std) over seeds of the performance (the velocity part of the return) and of the power penalty (the
# magnitude of its control-cost part), on the crawler
PAPER_POWER = {
    "crawler": {
        1e-4: {"sppo": ((11047.90, 126.20), (5631.42, 674.03)), "bodygen": ((9098.72, 558.26), (2745.84, 284.55))},
        1e-3: {"sppo": ((10191.15, 371.81), (5342.16, 584.25)), "bodygen": ((7501.61, 671.33), (5948.16, 254.84))},
        1e-2: {"sppo": ((9853.19, 229.37), (1582.48, 697.61)), "bodygen": ((8304.00, 497.56), (468.12, 516.33))},
        1e-1: {"sppo": ((10585.25, 146.80), (25.50, 22.27)), "bodygen": ((8974.48, 574.29), (26.34, 23.64))},
    }
}
# the paper's robustness tables (appendix: Table payload, in kg; Table disturb-force, in N; Table friction, the noise
# level X as a fraction): per level and method, (mean, std) of the performance (the forward-progress part of the
# evaluation return); the tables name no task, the crawler's like the other appendix experiments'
PAPER_DISTURB = {
    "crawler": {
        "payload": {
            0.2: {"sppo": (8675.08, 286.42), "bodygen": (5186.31, 659.87)},
            0.4: {"sppo": (6966.34, 473.43), "bodygen": (5116.54, 546.55)},
            0.6: {"sppo": (7347.46, 478.01), "bodygen": (4523.89, 536.99)},
        },
        "force": {
            2.0: {"sppo": (11557.31, 124.68), "bodygen": (6963.05, 450.48)},
            4.0: {"sppo": (11290.13, 164.54), "bodygen": (4621.82, 597.71)},
            6.0: {"sppo": (10875.23, 250.97), "bodygen": (2816.16, 857.83)},
        },
        "friction": {
            0.3: {"sppo": (11424.66, 112.08), "bodygen": (7326.04, 421.73)},
            0.5: {"sppo": (11333.43, 141.42), "bodygen": (6795.55, 493.31)},
            0.7: {"sppo": (10892.09, 149.72), "bodygen": (5062.85, 579.66)},
        },
    }
}
# the paper's Tables complexity-material and torque (appendix, manufacturability and torque limits), on the crawler:
# per cost coefficient c of the leader's objective and method, (mean, std) over seeds of each column: performance
# (the evaluation return), morphology complexity (bodies) and material cost (total mass, kg); performance and the
# limit-violation penalty
PAPER_MANUFACTURABILITY = {
    "crawler": {
        0.0: {
            "sppo": ((11047.90, 126.20), (16.40, 2.45), (1.71, 0.23)),
            "bodygen": ((9098.72, 558.26), (13.67, 2.08), (1.57, 0.32)),
        },
        1.0: {
            "sppo": ((7892.93, 349.84), (13.67, 2.03), (1.59, 0.18)),
            "bodygen": ((6531.37, 437.26), (9.67, 1.61), (1.32, 0.16)),
        },
        10.0: {
            "sppo": ((6825.47, 303.09), (8.25, 0.91), (0.94, 0.08)),
            "bodygen": ((5372.10, 364.79), (7.50, 1.24), (0.93, 0.10)),
        },
    }
}
PAPER_TORQUE = {
    "crawler": {
        0.01: {"sppo": ((7893.42, 84.62), (20210.50, 6503.22)), "bodygen": ((6311.75, 98.31), (11350.45, 5338.31))},
        0.1: {"sppo": ((3133.01, 70.44), (1106.45, 64.69)), "bodygen": ((3121.80, 54.03), (899.35, 49.40))},
    }
}
# the reward terms (`CoDesignEnv.reward_term_names`) of the power table: velocity and control cost
PERFORMANCE_TERM, POWER_TERM = "forward", "ctrl_cost"
# the paper's Table morph-prior (appendix, morphology priors): per condition and method, the final performance
# (mean, std over seeds; without a prior, Table 1's pusher runs) and the environment steps until the evaluation return
# first reaches the task's threshold (the paper gives them as "~8M"); a Crawler prior, then the Pusher
PAPER_MORPH_PRIOR = {
    "pusher": {
        "with prior": {"sppo": ((4822.59, 114.32), 8e6), "bodygen": ((4575.52, 112.78), 9e6)},
        "without prior": {"sppo": ((3462.77, 368.09), 32e6), "bodygen": ((2779.95, 509.18), 44e6)},
    }
}
MORPH_PRIOR_THRESHOLDS = {"pusher": 2500.0}  # the reward of the table's steps to threshold


def load_run(path: str) -> dict:
    """{path, meta, rows, summary} of a run directory: its config, metrics (one row per seed and update, by update)
    and the summary of its last call."""
    rd = RunDir(path)
    meta = rd.read_config()
    # one row per (seed, update), the last written winning: a run resumed from a checkpoint older than its last
    # logged update (a killed call) logs those updates again
    rows = list({(r.get("seed", 0), r.get("update")): r for r in rd.read_metrics()}.values())
    rows.sort(key=lambda r: (r.get("update") or 0, r.get("seed", 0)))
    if not rows:
        raise RunError(f"{path} has no metrics yet")
    summary = rd.read_summary()
    return {"path": path, "meta": meta, "rows": rows, "summary": summary}


_ENVS = {}


def _draw_design(task: str, morph, path: str) -> None:
    import envs_mjx
    from envs_mjx import render

    if task not in _ENVS:
        _ENVS[task] = envs_mjx.make(task)
    render.render_design_png(_ENVS[task], morph, path, width=480, height=360)


def _per_seed(rows, key):
    out = defaultdict(list)
    for r in rows:
        v = r.get(key)
        if v is not None:
            out[r.get("seed", 0)].append((r["transitions"], v))
    return out


def _last_at(rows, key, budget):
    """Per seed: (transitions, value) of the last ``key`` logged at or before ``budget`` transitions."""
    out = {}
    for seed, curve in _per_seed(rows, key).items():
        pts = [(t, v) for t, v in curve if t <= budget]
        if pts:
            out[seed] = pts[-1]
    return out


def _devices(run) -> tuple[list[str], int]:
    """The devices a run trained on (in order of first use) and how many of its calls did not record theirs."""
    per_call = call_devices(run["summary"], run["meta"])
    known = list(dict.fromkeys(d for d in per_call if d))
    return known, sum(d is None for d in per_call)


def _common_budget(rs_by_method: dict) -> dict | None:
    """Every method at the same number of transitions per seed: the shortest seed's run of any method. The final
    evaluations of runs of unequal length are not comparable; these are (the last evaluation at or before the
    budget, and the training return of the update that reached it)."""
    if len(rs_by_method) < 2:
        return None
    budget = min(
        max(t for t, _ in curve)
        for rs in rs_by_method.values()
        for r in rs
        for curve in _per_seed(r["rows"], "transitions").values()
    )
    out = {}
    for m, rs in sorted(rs_by_method.items()):
        ev = [p for r in rs for _, p in sorted(_last_at(r["rows"], "eval/episode_return", budget).items())]
        tr = [p for r in rs for _, p in sorted(_last_at(r["rows"], "train/episode_return", budget).items())]
        e, t = np.asarray([v for _, v in ev], float), np.asarray([v for _, v in tr], float)
        out[m] = {
            "eval_return": e.tolist(),
            "eval_transitions": [int(x) for x, _ in ev],
            "eval_mean": float(e.mean()) if e.size else None,
            "eval_std": float(e.std()) if e.size else None,
            "train_return": t.tolist(),
            "train_transitions": [int(x) for x, _ in tr],
            "train_mean": float(t.mean()) if t.size else None,
            "train_std": float(t.std()) if t.size else None,
        }
    return {"transitions": int(budget), "methods": out}


def make_report(run_paths, out_dir: str, note: str | None = None) -> dict:
    """Curves, design pictures and tables of the runs in ``run_paths`` in ``out_dir``: results.md|json over all
    tasks, and per task <task>.md|json, <task>_curve.png and <task>_<method>_seed<N>.png. Runs of one task and
    method pool their seeds. Returns {markdown, json, plots, results}."""
    runs = [load_run(p) for p in run_paths]
    os.makedirs(out_dir, exist_ok=True)
    groups = defaultdict(list)
    for r in runs:
        groups[(r["meta"]["task"], r["meta"]["method"])].append(r)
    results = aggregate(groups)
    plots = plot_curves(groups, results, out_dir)
    draw_designs(groups, results, out_dir)
    for task, res in sorted(results.items()):
        write_task_tables(task, res, {m: rs for (t, m), rs in groups.items() if t == task}, out_dir, note)
    md_path = os.path.join(out_dir, "results.md")
    js_path = os.path.join(out_dir, "results.json")
    with open(md_path, "w") as f:
        f.write(results_markdown(results, sorted({m for _, m in groups}), plots, note))
    with open(js_path, "w") as f:
        json.dump({"note": note, "results": results, "paper": PAPER}, f, indent=2)
    disturb = write_disturb_tables(disturb_results(runs), out_dir, note)
    constrained = constraint_tables(runs, out_dir, note)
    morph_prior = write_morph_prior_tables(runs, out_dir, note)
    out = {"markdown": md_path, "json": js_path, "plots": plots, "results": results}
    return {**out, **constrained, "disturb": disturb, "morph_prior": morph_prior}


# ------------------------------------------------------------------------------------------------- aggregate


def aggregate(groups: dict) -> dict:
    """{task: {method: result}} of runs grouped by (task, method) (`method_result`)."""
    results = {}
    for (task, method), rs in sorted(groups.items()):
        results.setdefault(task, {})[method] = method_result(task, rs)
    return results


def method_result(task: str, rs: list) -> dict:
    """One method's runs of a task, their seeds pooled: each seed's final return (its last evaluation, else its
    last training return) and trained transitions, the transitions to the task's threshold, the longest run's
    wall-clock over all its calls, and the updates after which a run went on from its learner file alone (fresh
    Adam, reset envs; `RunDir.restore`)."""
    finals, to_thr, walls, transitions = [], [], [], []
    thr = THRESHOLDS.get(task)
    for r in rs:
        ev = _per_seed(r["rows"], "eval/episode_return")
        tr = _per_seed(r["rows"], "train/episode_return")
        trained = _per_seed(r["rows"], "transitions")
        for seed in sorted(set(ev) | set(tr)):
            curve = ev.get(seed) or tr.get(seed)
            finals.append(curve[-1][1])
            transitions.append(max(t for t, _ in trained[seed]))  # trained, not up to the last evaluation
            to_thr.append(next((t for t, v in curve if thr is not None and v >= thr), None))
        wall = r["summary"].get("wall_clock_total_s", r["summary"].get("wall_clock_s"))  # all calls of a run
        if wall is not None:
            walls.append(wall)
    f = np.asarray(finals, float)
    return {
        "final_return": [float(x) for x in f],
        "mean": float(np.mean(f)) if f.size else None,
        "std": float(np.std(f)) if f.size else None,
        "seeds": int(f.size),
        "transitions": int(max(transitions)) if transitions else 0,
        "seed_transitions": [int(t) for t in transitions],  # per seed, in the order of final_return
        "wall_clock_s": float(max(walls)) if walls else None,
        "transitions_to_threshold": to_thr,
        "threshold": thr,
        "runs": [r["path"] for r in rs],
        "learner_resumes": sorted({int(u) for r in rs for u in r["summary"].get("learner_resumes", [])}),
    }


def _task_device(task_runs: dict) -> str:
    """The devices a task's runs trained on, and how many of their calls did not record theirs."""
    devices, unrecorded = [], 0
    for rs in task_runs.values():
        for r in rs:
            known, missing = _devices(r)
            devices += [d for d in known if d not in devices]
            unrecorded += missing
    device = ", ".join(devices) or "?"
    if unrecorded:
        device += f"; the device of {unrecorded} later call(s) not recorded"
    return device


# ------------------------------------------------------------------------------------------------- plots


def plot_curves(groups: dict, results: dict, out_dir: str) -> list:
    """<task>_curve.png per task: every method's evaluation (solid) and training (dashed) return, mean +- std over
    seeds, over transitions; dotted where a run resumed from its learner file; the paper's levels in sight."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plots = []
    for task in sorted({t for t, _ in groups}):
        fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=110)
        top = -math.inf
        for k, ((t, method), rs) in enumerate(sorted(groups.items())):
            if t == task:
                top = max(top, _plot_method(ax, rs, method, f"C{k}", results[task][method]["learner_resumes"]))
        _paper_levels(ax, task, top)
        ax.set_xlabel("transitions")
        ax.set_ylabel("episode return")
        ax.legend(fontsize=8)
        fig.tight_layout()
        p = os.path.join(out_dir, f"{task}_curve.png")
        fig.savefig(p)
        plt.close(fig)
        plots.append(p)
    return plots


def _plot_method(ax, rs: list, method: str, color: str, resumes: list) -> float:
    """One method's curves on ``ax``; returns the top of its bands (-inf where it has none)."""
    top = -math.inf
    # evaluation (deterministic) as the solid line; the stochastic training episodes dashed
    for key, style, what in (("eval/episode_return", "-", "eval"), ("train/episode_return", "--", "train")):
        curves = [c for r in rs for c in _per_seed(r["rows"], key).values()]
        if not curves:
            continue
        n = min(len(c) for c in curves)
        xs = np.asarray([x for x, _ in curves[0][:n]], float)
        ys = np.asarray([[y for _, y in c[:n]] for c in curves], float)
        m, sd = np.nanmean(ys, 0), np.nanstd(ys, 0)
        ax.plot(xs, m, style, color=color, label=f"{method} {what} ({len(curves)} seeds)")
        ax.fill_between(xs, m - sd, m + sd, color=color, alpha=0.2 if what == "eval" else 0.08)
        top = max(top, float(np.nanmax(m + sd)))
    for upd in resumes:  # where Adam and the envs started afresh
        ax.axvline(upd * rs[0]["meta"].get("transitions_per_update", 0), ls=":", lw=0.8, color=color)
    return top


def _paper_levels(ax, task: str, top: float) -> None:
    """The paper's returns of ``task`` as gray lines once ours (up to ``top``) are within sight of them, else
    named under the title; the title."""
    off_scale = []
    for method, (mu, _) in PAPER.get(task, {}).items():
        if top > 0.2 * mu:
            ax.axhline(mu, ls=":", lw=0.8, color="gray")
            ax.text(ax.get_xlim()[0], mu, f" paper {method}", fontsize=7, va="bottom", color="gray")
        else:
            off_scale.append(f"{method} {mu:,.0f}")
    ax.set_title(task)
    if off_scale:  # under the title, where it cannot cover a paper line's label or the legend
        ax.set_title("paper (off this scale): " + ", ".join(off_scale), loc="right", fontsize=7, color="gray")


def draw_designs(groups: dict, results: dict, out_dir: str) -> None:
    """<task>_<method>_seed<N>.png: the evolved design of every seed (designs/seed<N>.npz of its run, written at
    the end of each training call), listed in the method's result as ``designs``."""
    for (task, method), rs in sorted(groups.items()):
        pics = []
        for r in rs:
            for seed in r["meta"].get("seeds", []):
                src = os.path.join(r["path"], "designs", f"seed{seed}.npz")
                if os.path.exists(src):
                    dst = os.path.join(out_dir, f"{task}_{method}_seed{seed}.png")
                    _draw_design(task, load_design(src), dst)
                    pics.append(os.path.basename(dst))
        results[task][method]["designs"] = pics


# ------------------------------------------------------------------------------------------------- tables


def _fmt(mu, sd) -> str:
    if mu is None:
        return "-"
    return f"{mu:.2f} ± {sd:.2f}" if sd is not None and not math.isnan(sd) else f"{mu:.2f}"


def results_markdown(results: dict, methods: list, plots: list, note: str | None) -> str:
    """results.md: one row per task, our methods' final returns beside the paper's, and the curves."""
    lines = [
        "| task | "
        + " | ".join(f"{m} (ours)" for m in methods)
        + " | "
        + " | ".join(f"{m} (paper)" for m in PAPER_METHODS)
        + " | transitions |",
        "|---" * (2 + len(methods) + len(PAPER_METHODS)) + "|",
    ]
    for task, res in sorted(results.items()):
        ours = [_fmt(res[m]["mean"], res[m]["std"]) if m in res else "-" for m in methods]
        paper = [_fmt(*PAPER[task][m]) if task in PAPER and m in PAPER[task] else "-" for m in PAPER_METHODS]
        tr = max(r["transitions"] for r in res.values())
        lines.append(f"| {task} | " + " | ".join(ours) + " | " + " | ".join(paper) + f" | {tr:,} |")
    md = (
        "# Results\n\n"
        + (f"**{note}**\n\n" if note else "")
        + "Final evaluation return (deterministic policy), mean ± std over seeds.\n\n"
        + "\n".join(lines)
    )
    return md + "\n\n" + "\n".join(f"![{os.path.basename(p)}]({os.path.basename(p)})" for p in plots) + "\n"


def write_task_tables(task: str, res: dict, task_runs: dict, out_dir: str, note: str | None) -> None:
    """<task>.json and <task>.md: our numbers per method, where they came from, the paper's beside them, and every
    method at a common budget (`_common_budget`)."""
    common = _common_budget(task_runs)
    per_task = {
        "task": task,
        "device": _task_device(task_runs),
        "note": note,
        "methods": res,
        "common_budget": common,
        "paper": {m: {"mean": mu, "std": sd} for m, (mu, sd) in PAPER.get(task, {}).items()},
    }
    with open(os.path.join(out_dir, f"{task}.json"), "w") as f:
        json.dump(per_task, f, indent=2)
    rows = [
        f"# {task}: final evaluation return ({per_task['device']})",
        "",
        *([f"**{note}**", ""] if note else []),
        *_final_table(task, res),
    ]
    for m, r in sorted(res.items()):
        if r["learner_resumes"]:
            rows += [
                "",
                f"{m}: resumed from its learner file (fresh Adam states, reset envs; dotted lines in the "
                f"curve) after update {', '.join(str(u) for u in r['learner_resumes'])}.",
            ]
    if common:
        rows += _common_table(common)
    rows += ["", f"![{task}_curve.png]({task}_curve.png)", ""]
    for m, r in sorted(res.items()):
        if r.get("designs"):
            rows += [f"Evolved designs, {m} (seeds in order):", "", " ".join(f"![{p}]({p})" for p in r["designs"]), ""]
    with open(os.path.join(out_dir, f"{task}.md"), "w") as f:
        f.write("\n".join(rows))


def _final_table(task: str, res: dict) -> list:
    """The Markdown rows of a task's final returns, one per method."""
    rows = [
        "| method | ours (mean ± std) | seeds | per seed | transitions per run | wall-clock per run (s) "
        f"| transitions to {THRESHOLDS.get(task)} | paper |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for m, r in sorted(res.items()):
        hits = ", ".join("-" if h is None else f"{h:,}" for h in r["transitions_to_threshold"])
        wall = "-" if r["wall_clock_s"] is None else f"{r['wall_clock_s']:.0f}"
        pm = PAPER.get(task, {}).get(m)
        per = r["seed_transitions"]  # seeds trained for unequal lengths (e.g. splits continued apart): each one's
        trained = f"{r['transitions']:,}" if len(set(per)) <= 1 else ", ".join(f"{t:,}" for t in per)
        rows.append(
            f"| {m} | {_fmt(r['mean'], r['std'])} | {r['seeds']} | "
            + ", ".join(f"{x:.1f}" for x in r["final_return"])
            + f" | {trained} | {wall} | {hits} | {_fmt(*pm) if pm else '-'} |"
        )
    return rows


def _common_table(common: dict) -> list:
    """The Markdown rows of every method at the common budget: the last evaluation and the training return there."""
    rows = [
        "",
        f"At a common budget, {common['transitions']:,} transitions per seed (the shortest run's): "
        "the last evaluation at or before it (at transitions) and the training return there.",
        "",
        "| method | eval (mean ± std) | per seed (at transitions) | train return (mean ± std) |",
        "|---|---|---|---|",
    ]
    for m, c in common["methods"].items():
        per = ", ".join(f"{v:.1f} ({t:,})" for v, t in zip(c["eval_return"], c["eval_transitions"]))
        rows.append(
            f"| {m} | {_fmt(c['eval_mean'], c['eval_std'])} | {per or '-'} | {_fmt(c['train_mean'], c['train_std'])} |"
        )
    return rows


# -------------------------------------------------------------------------------- final evaluations per seed


def _final_evals(rows, key) -> list:
    """Each seed's last logged ``key`` (its final evaluation), in seed order."""
    return [curve[-1][1] for _, curve in sorted(_per_seed(rows, key).items())]


def _stats(xs: list) -> dict:
    x = np.asarray(xs, float)
    return {
        "per_seed": x.tolist(),
        "mean": float(x.mean()) if x.size else None,
        "std": float(x.std()) if x.size else None,
    }


def _cell(ours: dict | None, what: str) -> str:
    """Ours as mean ± std (seeds); "not run" without a run, "-" for runs that logged no reward terms."""
    if ours is None:
        return "not run"
    if ours[what]["mean"] is None:
        return "-"
    return f"{_fmt(ours[what]['mean'], ours[what]['std'])} ({len(ours[what]['per_seed'])})"


# ------------------------------------------------------------------------------------------------- robustness

# the tables of `sppo eval --disturb` (docs/cli.md): kind -> (title, row label of a level)
DISTURB_TABLES = {
    "payload": ("payload constraint (Table payload)", lambda x: f"{x:g} kg"),
    "force": ("external disturbance forces (Table disturb-force)", lambda x: f"{x:g} N"),
    "friction": ("terrain friction noise (Table friction)", lambda x: f"{100 * x:g}%"),
}


def disturb_results(runs: list) -> dict:
    """{task: {kind: {level: {method: stats}}}} of the runs' ``eval_disturb.json`` entries (`sppo eval --disturb`),
    their seeds pooled per task, kind, level and method: the performance is each seed's forward-progress part of
    the evaluation return (``eval/return_forward``), or its whole return on tasks without that term."""
    pooled = defaultdict(list)
    for r in runs:
        path = os.path.join(r["path"], "eval_disturb.json")
        if not os.path.exists(path):
            continue
        with open(path) as f:
            entries = json.load(f).get("entries", [])
        for e in entries:
            perf = e.get(f"eval/return_{PERFORMANCE_TERM}", e.get("eval/episode_return"))
            pooled[(r["meta"]["task"], e["kind"], float(e["level"]), r["meta"]["method"])].append(perf)
    out = {}
    for (task, kind, level, method), xs in sorted(pooled.items()):
        out.setdefault(task, {}).setdefault(kind, {}).setdefault(level, {})[method] = _stats(xs)
    return out


def disturb_markdown(task: str, kind: str, res: dict, note: str | None) -> str:
    """One robustness table in the paper's layout: a row per level (the paper's and any other evaluated), ours
    (mean ± std (seeds)) beside the paper's per method, "not run" where no run was evaluated at the level."""
    title, label = DISTURB_TABLES[kind]
    paper = PAPER_DISTURB.get(task, {}).get(kind, {})
    methods = ("sppo", "bodygen")
    lines = ["| level | " + " | ".join(f"{m} (ours) | {m} (paper)" for m in methods) + " |", "|---" * 5 + "|"]
    for level in sorted(set(paper) | set(res)):
        cells = []
        for m in methods:
            ours, pm = res.get(level, {}).get(m), paper.get(level, {}).get(m)
            cells += [f"{_fmt(ours['mean'], ours['std'])} ({len(ours['per_seed'])})" if ours else "not run"]
            cells += [_fmt(*pm) if pm else "-"]
        lines.append(f"| {label(level)} | " + " | ".join(cells) + " |")
    return (
        f"# {task}: {title}\n\n"
        + (f"**{note}**\n\n" if note else "")
        + "Evaluation under each level (`sppo eval RUN --disturb`): the forward-progress part of the return, "
        "mean ± std (seeds).\n\n" + "\n".join(lines) + "\n"
    )


def write_disturb_tables(results: dict, out_dir: str, note: str | None) -> list:
    """<task>_<kind>.md|json for every task and kind evaluated (ours and the paper's per level and method);
    returns the .md paths."""
    paths = []
    for task, kinds in sorted(results.items()):
        for kind, res in sorted(kinds.items()):
            path = os.path.join(out_dir, f"{task}_{kind}.md")
            with open(path, "w") as f:
                f.write(disturb_markdown(task, kind, res, note))
            paper = {f"{x:g}": v for x, v in PAPER_DISTURB.get(task, {}).get(kind, {}).items()}
            ours = {f"{x:g}": v for x, v in res.items()}
            with open(os.path.join(out_dir, f"{task}_{kind}.json"), "w") as f:
                json.dump({"task": task, "kind": kind, "note": note, "ours": ours, "paper": paper}, f, indent=2)
            paths.append(path)
    return paths


# --------------------------------------------------------------------- constraint tables (power, leader costs)


@dataclasses.dataclass(frozen=True)
class Constraint:
    """One constraint table of the paper's appendix: the env option that holds its coefficient (a run belongs to the
    table when its config sets it), the coefficients of the paper's rows, the columns as (header, evaluation key,
    shown as a magnitude), the paper's numbers per coefficient and method (one (mean, std) per column), and the
    coefficient's symbol and what it weighs, for the table's text."""

    title: str
    option: str
    coefs: tuple
    columns: tuple
    paper: dict
    symbol: str = "c"
    weighs: str = "cost coefficient c of the leader's objective"


def _constraints() -> dict:
    from experiments.presets import MANUFACTURING_WEIGHTS, POWER_WEIGHTS, TORQUE_PENALTY_WEIGHTS

    return {
        "power": Constraint(
            "power constraint (Table control-effort)",
            "ctrl_cost_weight",
            POWER_WEIGHTS,
            (
                ("performance", f"eval/return_{PERFORMANCE_TERM}", False),
                ("power penalty", f"eval/return_{POWER_TERM}", True),
            ),
            PAPER_POWER,
            "w",
            "control-cost weight w of the reward (performance: the velocity part of the return; power penalty: the "
            "magnitude of its control-cost part)",
        ),
        "manufacturability": Constraint(
            "manufacturability constraint (Table complexity-material)",
            "manufacturing_weight",
            MANUFACTURING_WEIGHTS,
            (
                ("performance", "eval/episode_return", False),
                ("complexity", "eval/num_bodies", False),
                ("material cost", "eval/total_mass", False),
            ),
            PAPER_MANUFACTURABILITY,
        ),
        "torque": Constraint(
            "torque limits (Table torque)",
            "torque_penalty_weight",
            TORQUE_PENALTY_WEIGHTS,
            (
                ("performance", "eval/episode_return", False),
                ("violation penalty", "eval/return_torque_violation", True),
            ),
            PAPER_TORQUE,
        ),
    }


def constraint_results(runs: list, spec: Constraint) -> dict:
    """{task: {c: {method: {header: stats}}}} of the runs whose config sets ``spec.option``, their seeds pooled per
    task, c and method: each seed's final evaluation of every column's key (magnitudes where the column says so)."""
    pooled = defaultdict(lambda: defaultdict(list))
    for r in runs:
        c = (r["meta"].get("config", {}).get("env") or {}).get(spec.option)
        if c is None:
            continue
        cell = pooled[(r["meta"]["task"], float(c), r["meta"]["method"])]
        for head, key, magnitude in spec.columns:
            cell[head] += [abs(v) if magnitude else v for v in _final_evals(r["rows"], key)]
    out = {}
    for (task, c, method), cell in sorted(pooled.items()):
        out.setdefault(task, {}).setdefault(c, {})[method] = {h: _stats(cell[h]) for h, _, _ in spec.columns}
    return out


def constraint_markdown(task: str, res: dict, spec: Constraint, note: str | None, designs: dict) -> str:
    """A constraint table in the paper's layout: a row per coefficient c (the paper's and any other run), per column
    each method's ours (mean ± std (seeds)) beside the paper's, "not run" without a run; then each run's designs."""
    methods = ("sppo", "bodygen")
    paper = spec.paper.get(task, {})
    head = " | ".join(f"{h} {m} (ours) | {m} (paper)" for h, _, _ in spec.columns for m in methods)
    lines = [f"| {spec.symbol} | {head} |", "|---" * (1 + 2 * len(methods) * len(spec.columns)) + "|"]
    for c in sorted(set(spec.coefs) | set(res)):
        cells = []
        for i, (h, _, _) in enumerate(spec.columns):
            for m in methods:
                pm = paper.get(c, {}).get(m)
                cells += [_cell(res.get(c, {}).get(m), h), _fmt(*pm[i]) if pm else "-"]
        lines.append(f"| {c:g} | " + " | ".join(cells) + " |")
    keys = ", ".join(f"{h}: `{k}`" + (" (magnitude)" if mag else "") for h, k, mag in spec.columns)
    pics = [
        f"{spec.symbol} = {c:g}, {m}: " + " ".join(f"![{p}]({p})" for p in ps) for (c, m), ps in sorted(designs.items())
    ]
    return (
        f"# {task}: {spec.title}\n\n"
        + (f"**{note}**\n\n" if note else "")
        + f"Final evaluation (deterministic policy) per {spec.weighs}; {keys}; "
        "mean ± std (seeds).\n\n"
        + "\n".join(lines)
        + "\n"
        + ("\nEvolved designs (seeds in order):\n\n" + "\n\n".join(pics) + "\n" if pics else "")
    )


def _constraint_designs(runs: list, task: str, name: str, spec: Constraint, out_dir: str) -> dict:
    """{(c, method): [png]}: every seed's evolved design of each run of the table (where it saved one)."""
    out = defaultdict(list)
    for r in runs:
        c = (r["meta"].get("config", {}).get("env") or {}).get(spec.option)
        if c is None or r["meta"]["task"] != task:
            continue
        for seed in r["meta"].get("seeds", []):
            src = os.path.join(r["path"], "designs", f"seed{seed}.npz")
            if os.path.exists(src):
                png = f"{task}_{name}_{r['meta']['method']}_{spec.symbol}{float(c):g}_seed{seed}.png"
                _draw_design(task, load_design(src), os.path.join(out_dir, png))
                out[(float(c), r["meta"]["method"])].append(png)
    return dict(out)


def constraint_tables(runs: list, out_dir: str, note: str | None) -> dict:
    """<task>_<name>.md|json of every constraint table some run belongs to; returns {name: [md paths]}."""
    out = {}
    for name, spec in _constraints().items():
        out[name] = []
        for task, res in sorted(constraint_results(runs, spec).items()):
            designs = _constraint_designs(runs, task, name, spec, out_dir)
            path = os.path.join(out_dir, f"{task}_{name}.md")
            with open(path, "w") as f:
                f.write(constraint_markdown(task, res, spec, note, designs))
            paper = {
                f"{c:g}": {m: {h: p[i] for i, (h, _, _) in enumerate(spec.columns)} for m, p in by_m.items()}
                for c, by_m in spec.paper.get(task, {}).items()
            }
            ours = {f"{c:g}": v for c, v in res.items()}
            with open(os.path.join(out_dir, f"{task}_{name}.json"), "w") as f:
                json.dump({"task": task, "note": note, "option": f"env.{spec.option}", "ours": ours, "paper": paper}, f)
            out[name].append(path)
    return out


# ------------------------------------------------------------------------------------------------- morphology priors


def steps_to_threshold(rows: list, threshold: float) -> dict:
    """{seed: environment steps (the run's transitions, design steps included) of the first evaluation whose return
    reaches ``threshold``, None where none does}, over the seeds that logged an evaluation."""
    return {
        seed: next((t for t, v in curve if v >= threshold), None)
        for seed, curve in sorted(_per_seed(rows, "eval/episode_return").items())
    }


def morph_prior_results(runs: list) -> dict:
    """{task: {condition: {method: {performance, steps, reached, seeds}}}} of the runs of a task with a threshold in
    `MORPH_PRIOR_THRESHOLDS`, for tasks where at least one run started from a morphology prior (config
    ``morph_prior``): condition "with prior" or "without prior", seeds pooled; performance is each seed's final
    evaluation, steps the steps to threshold of the seeds that reached it (`steps_to_threshold`)."""
    pooled = defaultdict(lambda: {"performance": [], "steps": [], "seeds": 0})
    with_prior = set()
    for r in runs:
        task = r["meta"]["task"]
        if task not in MORPH_PRIOR_THRESHOLDS:
            continue
        has = bool(r["meta"].get("config", {}).get("morph_prior"))
        with_prior |= {task} if has else set()
        cell = pooled[(task, "with prior" if has else "without prior", r["meta"]["method"])]
        cell["performance"] += _final_evals(r["rows"], "eval/episode_return")
        hits = steps_to_threshold(r["rows"], MORPH_PRIOR_THRESHOLDS[task])
        cell["steps"] += [h for h in hits.values() if h is not None]
        cell["seeds"] += len(hits)
    out = {}
    for (task, cond, method), cell in sorted(pooled.items()):
        if task in with_prior:
            out.setdefault(task, {}).setdefault(cond, {})[method] = {
                "performance": _stats(cell["performance"]),
                "steps": _stats(cell["steps"]),
                "reached": len(cell["steps"]),
                "seeds": cell["seeds"],
            }
    return out


def _steps(x: float) -> str:
    return f"{x / 1e6:.1f}M"


def _prior_cells(ours: dict | None, paper) -> tuple[list, list]:
    """([performance ours, paper], [steps ours, paper]) of one condition and method: ours as mean ± std (seeds) and
    the steps as mean ± std over the seeds that reached the threshold (reached/seeds); "not run" without a run."""
    perf_p = _fmt(*paper[0]) if paper else "-"
    steps_p = f"~{paper[1] / 1e6:.0f}M" if paper else "-"
    if ours is None:
        return ["not run", perf_p], ["not run", steps_p]
    p, st = ours["performance"], ours["steps"]
    perf = f"{_fmt(p['mean'], p['std'])} ({len(p['per_seed'])})"
    n = f"({ours['reached']}/{ours['seeds']})"
    steps = f"{_steps(st['mean'])} ± {_steps(st['std'])} {n}" if ours["reached"] else f"not reached {n}"
    return [perf, perf_p], [steps, steps_p]


def morph_prior_markdown(task: str, res: dict, note: str | None) -> str:
    """The morph-prior table in the paper's layout (Table morph-prior): rows with / without prior, the performance
    and the steps to threshold per method, ours beside the paper's."""
    methods = ("sppo", "bodygen")
    thr = MORPH_PRIOR_THRESHOLDS[task]
    head = " | ".join(
        f"{what} {m} (ours) | {m} (paper)" for what in ("performance", "steps to threshold") for m in methods
    )
    lines = [f"| condition | {head} |", "|---" * 9 + "|"]
    for cond in ("with prior", "without prior"):
        cells = [
            _prior_cells(res.get(cond, {}).get(m), PAPER_MORPH_PRIOR.get(task, {}).get(cond, {}).get(m))
            for m in methods
        ]
        lines.append(f"| {cond} | " + " | ".join(c for i in (0, 1) for pair in cells for c in pair[i]) + " |")
    return (
        f"# {task}: morphology priors\n\n"
        + (f"**{note}**\n\n" if note else "")
        + "Performance: the final evaluation return (deterministic policy), mean ± std (seeds). Steps to threshold: "
        f"environment steps until the evaluation return first reaches {thr:g}, mean ± std over the seeds that reached "
        "it (reached/seeds).\n\n" + "\n".join(lines) + "\n"
    )


def write_morph_prior_tables(runs: list, out_dir: str, note: str | None) -> list:
    """The morph-prior table of every task that has one (`morph_prior_results`); returns the .md files."""
    return [
        write_morph_prior_table(task, res, out_dir, note) for task, res in sorted(morph_prior_results(runs).items())
    ]


def write_morph_prior_table(task: str, res: dict, out_dir: str, note: str | None) -> str:
    """<task>_morph_prior.md and <task>_morph_prior.json (ours and the paper's numbers); returns the .md."""
    path = os.path.join(out_dir, f"{task}_morph_prior.md")
    with open(path, "w") as f:
        f.write(morph_prior_markdown(task, res, note))
    paper = {
        cond: {m: {"performance": p[0], "steps_to_threshold": p[1]} for m, p in by_m.items()}
        for cond, by_m in PAPER_MORPH_PRIOR.get(task, {}).items()
    }
    js = {"task": task, "note": note, "threshold": MORPH_PRIOR_THRESHOLDS[task], "ours": res, "paper": paper}
    with open(os.path.join(out_dir, f"{task}_morph_prior.json"), "w") as f:
        json.dump(js, f, indent=2)
    return path
