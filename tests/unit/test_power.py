"""The power experiment (the paper's appendix, power constraint): the control-cost weight w of the reward changes
that term alone, bad weights are one-line errors, the `power` preset expands to the paper's runs, and `sppo report`
renders its table in the paper's layout from run directories."""

import dataclasses
import json
import math

import numpy as np
import pytest

import envs_mjx
from envs_mjx import tasks
from experiments import presets, report
from experiments.cli import main, run_tag
from sppo_jax.config import ConfigError, TrainConfig


def _crawler_step(w, seed=0):
    """(total, terms, effort) of one crawler control step of random states and controls, control-cost weight w;
    effort: the mean squared control over the body's actuators (the paper's Equation velocity_reward_3d)."""
    rng = np.random.default_rng(seed)
    cfg = dataclasses.replace(tasks.TASK_CONFIGS["crawler"], ctrl_cost_weight=w)
    q0, q1 = rng.normal(size=(2, 40))
    ctrl, mask = rng.normal(size=28) * 50.0, rng.random(28) < 0.6
    total, terms = tasks.reward_terms(np, cfg, None, 0.04, q0, q1, ctrl, mask)
    return total, terms, float(np.sum(np.where(mask, ctrl**2, 0.0)) / mask.sum())


@pytest.mark.parametrize("w", presets.POWER_WEIGHTS)
def test_the_weight_changes_the_control_cost_term_alone(w):
    total0, terms0, effort = _crawler_step(0.0)
    total, terms, _ = _crawler_step(w)
    assert set(terms0) == {"forward"} and set(terms) == {"forward", "ctrl_cost"}
    assert terms["forward"] == terms0["forward"]  # the velocity part, bit for bit
    assert terms["ctrl_cost"] == pytest.approx(-w * effort, rel=1e-14)
    assert total - total0 == pytest.approx(-w * effort, rel=1e-12)


@pytest.mark.parametrize("bad", [-1e-4, math.nan, math.inf])
def test_a_bad_weight_is_a_one_line_error(capsys, bad):
    with pytest.raises(ConfigError, match=r"env.ctrl_cost_weight must be >= 0 and finite") as e:
        TrainConfig(task="crawler", env={"ctrl_cost_weight": bad})
    assert len(str(e.value).splitlines()) == 1
    with pytest.raises(ValueError, match="ctrl_cost_weight must be >= 0 and finite"):
        envs_mjx.make("crawler", ctrl_cost_weight=bad)
    assert main(["train", "crawler", "--set", f"env.ctrl_cost_weight={bad}"]) == 2
    err = capsys.readouterr().err.strip()  # nan on the command line is text, not a number: also one line
    assert "env.ctrl_cost_weight must be" in err and len(err.splitlines()) == 1, err


def test_the_power_preset_expands_to_the_papers_runs(monkeypatch, tmp_path, capsys):
    runs = presets.expand("power", "crawler")
    want = [
        ("crawler", m, {"env": {"ctrl_cost_weight": w}}) for w in (1e-4, 1e-3, 1e-2, 1e-1) for m in ("sppo", "bodygen")
    ]
    assert runs == want
    # `sppo train crawler --preset power` trains each of them, 7 seeds by default, each into its own directory
    import experiments.run

    trained = []
    monkeypatch.setattr(experiments.run, "train_run", lambda cfg, out, seeds, **kw: trained.append((cfg, out, seeds)))
    assert main(["train", "crawler", "--preset", "power", "--base", "smoke", "--out", str(tmp_path)]) == 0
    assert [(c.task, c.method, c.env.ctrl_cost_weight) for c, _, _ in trained] == [
        (t, m, e["env"]["ctrl_cost_weight"]) for t, m, e in want
    ]
    assert all(seeds == list(range(7)) for _, _, seeds in trained)
    assert [out for _, out, _ in trained] == [str(tmp_path / run_tag(*r)) for r in want]
    assert len({out for _, out, _ in trained}) == 8
    assert envs_mjx.make("crawler", **trained[-1][0].env.as_dict()).config.ctrl_cost_weight == 0.1
    capsys.readouterr()
    assert main(["list"]) == 0 and "experiment:power" in capsys.readouterr().out


def _fake_run(root, method, w, finals, terms=True):
    """A run directory as `sppo train` writes it, with a config of weight w and per seed two evaluations, the last
    of (velocity part, control-cost part) ``finals[seed]``; without ``terms``, the return alone (an older run)."""
    path = root / f"crawler-{method}-{w:g}"
    path.mkdir()
    cfg = TrainConfig(task="crawler", method=method, env={"ctrl_cost_weight": w})
    meta = {"config": cfg.to_dict(), "seeds": list(range(len(finals))), "task": "crawler", "method": method}
    (path / "config.json").write_text(json.dumps(meta))
    rows = []
    for seed, (fwd, ctrl) in enumerate(finals):
        for u, scale in ((1, 0.5), (2, 1.0)):
            rows.append(
                {
                    "update": u,
                    "seed": seed,
                    "transitions": 1000.0 * u,
                    "train/episode_return": scale * (fwd + ctrl),
                    "eval/episode_return": scale * (fwd + ctrl),
                    **({"eval/return_forward": scale * fwd, "eval/return_ctrl_cost": scale * ctrl} if terms else {}),
                }
            )
    (path / "metrics.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    return str(path)


def test_the_report_renders_the_power_table_in_the_papers_layout(tmp_path):
    runs = [
        _fake_run(tmp_path, "sppo", 1e-4, [(1000.0, -300.0), (1200.0, -500.0)]),
        _fake_run(tmp_path, "bodygen", 1e-4, [(800.0, -100.0)]),
        _fake_run(tmp_path, "sppo", 1e-2, [(900.0, -40.0), (700.0, -20.0)]),
        _fake_run(tmp_path, "bodygen", 1e-1, [(900.0, -40.0)], terms=False),
    ]
    out = report.make_report(runs, str(tmp_path / "rep"), note="fake runs")
    assert out["power"] == [str(tmp_path / "rep" / "crawler_power.md")]
    md = (tmp_path / "rep" / "crawler_power.md").read_text()
    lines = md.splitlines()
    assert "**fake runs**" in lines
    head = next(x for x in lines if x.startswith("| w |"))
    assert head.split(" | ")[1:5] == [
        "performance sppo (ours)",
        "sppo (paper)",
        "performance bodygen (ours)",
        "bodygen (paper)",
    ]
    row = {x.split(" | ")[0]: x.split(" | ")[1:] for x in lines if x.startswith("| 0.")}
    assert list(row) == ["| 0.0001", "| 0.001", "| 0.01", "| 0.1"]  # the paper's weights, in its order
    assert row["| 0.0001"][:4] == ["1100.00 ± 100.00 (2)", "11047.90 ± 126.20", "800.00 ± 0.00 (1)", "9098.72 ± 558.26"]
    assert row["| 0.0001"][4:8] == [
        "400.00 ± 100.00 (2)",
        "5631.42 ± 674.03",
        "100.00 ± 0.00 (1)",
        "2745.84 ± 284.55 |",
    ]
    assert row["| 0.01"][0] == "800.00 ± 100.00 (2)" and row["| 0.01"][4] == "30.00 ± 10.00 (2)"
    assert row["| 0.01"][2] == "not run" and row["| 0.001"][0] == "not run"
    assert row["| 0.1"][1] == "10585.25 ± 146.80" and row["| 0.1"][7] == "26.34 ± 23.64 |"
    assert row["| 0.1"][2] == "-" and row["| 0.1"][0] == "not run"  # a run without the terms, a missing one
    js = json.loads((tmp_path / "rep" / "crawler_power.json").read_text())
    assert js["ours"]["0.0001"]["sppo"]["power penalty"]["per_seed"] == [300.0, 500.0]
    assert js["paper"]["0.1"]["sppo"] == {"performance": [10585.25, 146.8], "power penalty": [25.5, 22.27]}
