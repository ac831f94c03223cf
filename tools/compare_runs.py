"""A learning A/B of training runs (`sppo train` folders) that differ in one setting: per run and seed, the mean
training return of the first and of the last ``--last`` updates and the final evaluation returns; per run the
mean over seeds with its standard error; and each run's difference from the first run, with the difference's
standard error (seeds independent). Whether a setting that should not change learning (e.g. bf16 activations)
does so is then a difference against its error, not a reading of curves.

    python tools/compare_runs.py runs/ab/float32 runs/ab/bfloat16 [--key train/episode_return] [--last 10]
        [--out runs/ab/compare.json]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # the repository, run as a script
from experiments.rundir import RunDir, RunError  # noqa: E402


def load(run: str, key: str) -> dict:
    """{"curves": {seed: [value per update, in update order]}, "final_eval": [per seed] or None} of a run folder,
    read through `experiments.rundir.RunDir` (an update logged again by a resumed call: its last row)."""
    rd = RunDir(run)
    if not os.path.isfile(rd.metrics_path):
        raise FileNotFoundError(f"{run}: no metrics.jsonl (not an `sppo train` run folder)")
    curves = {}
    for row in rd.read_metrics():
        if row.get(key) is not None and row.get("update") is not None and row.get("seed") is not None:
            curves.setdefault(int(row["seed"]), {})[int(row["update"])] = float(row[key])
    if not curves:
        raise ValueError(f"{run}: no {key!r} in metrics.jsonl")
    final = rd.read_summary().get("final_eval_return")
    return {"curves": {s: [c[u] for u in sorted(c)] for s, c in sorted(curves.items())}, "final_eval": final}


def _mean_se(xs: list) -> tuple[float, float]:
    """Mean and its standard error (sample std / sqrt n; 0 for one value)."""
    n = len(xs)
    mu = sum(xs) / n
    sd = math.sqrt(sum((x - mu) ** 2 for x in xs) / (n - 1)) if n > 1 else 0.0
    return mu, sd / math.sqrt(n)


def compare(runs: list, key: str = "train/episode_return", last: int = 10) -> dict:
    """The A/B's numbers (module docstring) of the run folders ``runs``; the first is the baseline."""
    out = {"key": key, "last": last, "runs": {}}
    for run in runs:
        r = load(run, key)
        first = {s: sum(c[:last]) / len(c[:last]) for s, c in r["curves"].items()}
        late = {s: sum(c[-last:]) / len(c[-last:]) for s, c in r["curves"].items()}
        entry = {
            "seeds": list(r["curves"]),
            "updates": min(len(c) for c in r["curves"].values()),
            "first": first,
            "last": late,
            "first_mean_se": _mean_se(list(first.values())),
            "last_mean_se": _mean_se(list(late.values())),
            "final_eval": r["final_eval"],
            "final_eval_mean_se": _mean_se(r["final_eval"]) if r["final_eval"] else None,
        }
        out["runs"][run] = entry
    base = out["runs"][runs[0]]
    for run in runs[1:]:
        e = out["runs"][run]
        for what in ("last", "final_eval"):
            a, b = base[f"{what}_mean_se"], e[f"{what}_mean_se"]
            if a and b:
                e[f"{what}_difference"] = (b[0] - a[0], math.hypot(a[1], b[1]))
    return out


def markdown(res: dict) -> str:
    """The A/B as a table: one row per run."""
    k, lines = res["last"], []
    lines.append(
        f"| run | seeds | updates | {res['key']}, first {k} | last {k} | last {k} - first run's | final eval "
        "| final eval - first run's |"
    )
    lines.append("|---|---|---|---|---|---|---|---|")
    pm = lambda t: f"{t[0]:.2f} ± {t[1]:.2f}" if t else "n/a"  # noqa: E731
    for run, e in res["runs"].items():
        lines.append(
            f"| {run} | {len(e['seeds'])} | {e['updates']} | {pm(e['first_mean_se'])} | {pm(e['last_mean_se'])} | "
            f"{pm(e.get('last_difference'))} | {pm(e['final_eval_mean_se'])} | {pm(e.get('final_eval_difference'))} |"
        )
    return "\n".join(lines) + "\n\n(mean over seeds ± its standard error; a difference ± the standard error of it)\n"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("runs", nargs="+", help="run folders; the first is the baseline")
    p.add_argument("--key", default="train/episode_return", help="the metric (default train/episode_return)")
    p.add_argument("--last", type=int, default=10, help="updates averaged at the start and at the end (default 10)")
    p.add_argument("--out", default=None, help="write the numbers as JSON here (and the table beside it, .md)")
    a = p.parse_args(argv)
    if a.last < 1:
        p.error(f"--last must be >= 1, got {a.last}")
    try:
        res = compare(a.runs, a.key, a.last)
    except (FileNotFoundError, ValueError, RunError) as e:
        p.error(str(e))
    table = markdown(res)
    print(table, end="")
    if a.out:
        with open(a.out, "w") as fh:
            json.dump(res, fh, indent=2)
        with open(os.path.splitext(a.out)[0] + ".md", "w") as fh:
            fh.write(table)
        print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
