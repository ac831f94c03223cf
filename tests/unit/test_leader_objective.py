"""The leader-only objective terms (the paper's appendix, manufacturability and torque limits): each option changes
exactly the quantity it names, the terms join the design return and nothing else, bad values are one-line errors,
the presets expand to the paper's runs, and `sppo report` renders both tables from run directories."""

import dataclasses
import json
import math

import jax.numpy as jnp
import numpy as np
import pytest

import envs_mjx
from envs_mjx import tasks
from experiments import presets, report
from experiments.cli import main, run_tag
from sppo_jax import episodes
from sppo_jax.config import ConfigError, TrainConfig

CRAWLER = tasks.TASK_CONFIGS["crawler"]


def test_the_manufacturing_cost_is_c_times_bodies_and_mass():
    cfg = dataclasses.replace(CRAWLER, manufacturing_weight=10.0)
    assert tasks.leader_term_names(cfg) == ("complexity", "material")
    assert tasks.manufacturing_terms(cfg, 13, 1.25) == {"complexity": -130.0, "material": -12.5}


def test_the_cap_clips_every_joints_torque_and_the_violation_is_the_excess():
    rng = np.random.default_rng(0)
    gear = np.concatenate([[0.0, 20.0, 50.0], rng.uniform(20.0, 400.0, 25)])
    ctrl = rng.normal(size=28) * 2.0
    cfg = dataclasses.replace(CRAWLER, torque_limit=50.0, torque_penalty_weight=0.01)
    assert tasks.leader_term_names(cfg) == ("torque_violation",)
    applied = gear * np.clip(tasks.capped_control(np, cfg, ctrl, gear), -1.0, 1.0)  # MuJoCo clips to ctrlrange
    for g, c, a in zip(gear, ctrl, applied):
        torque = g * min(max(c, -1.0), 1.0)
        assert a == pytest.approx(min(max(torque, -50.0), 50.0), rel=1e-12, abs=1e-12)
    excess = sum(max(abs(g * min(max(c, -1.0), 1.0)) - 50.0, 0.0) for g, c in zip(gear, ctrl))
    assert excess > 0
    assert tasks.torque_violation(np, cfg, ctrl, gear) == pytest.approx(-0.01 * excess, rel=1e-12)


def test_off_by_default_no_term_and_no_cap():
    env = envs_mjx.make("crawler")
    assert (env.config.manufacturing_weight, env.config.torque_limit, env.config.torque_penalty_weight) == (
        0.0,
        math.inf,
        0.0,
    )
    assert env.leader_term_names == () and env.reward_term_names == ("forward", "ctrl_cost")
    on = envs_mjx.make("crawler", manufacturing_weight=1.0, torque_limit=50.0, torque_penalty_weight=0.1)
    assert on.reward_term_names == ("forward", "ctrl_cost")  # not parts of the reward
    assert on.leader_term_names == ("complexity", "material", "torque_violation")


def test_the_cpu_path_caps_the_torque_as_mujocos_force_range():
    from envs_mjx.cpu import CPUEnv

    env = CPUEnv(envs_mjx.make("crawler", torque_limit=50.0), seed=0)
    env.start_initial_body()
    ctrl = np.random.default_rng(1).normal(size=env.template.num_nodes) * 2.0
    env.step(control=ctrl)
    m, d, body = env.model, env.data, env.body
    for i in np.flatnonzero(np.asarray(env.morph.exists))[1:]:
        a, g = body.actuator[i], m.actuator_gear[body.actuator[i], 0]
        want = min(max(g * min(max(ctrl[i], -1.0), 1.0), -50.0), 50.0)
        assert (
            d.qfrc_actuator[body.dof[i]] == pytest.approx(want, rel=1e-12) and abs(d.actuator_force[a] * g) <= 50 + 1e-9
        )


@pytest.mark.parametrize(
    "option, bad, message",
    [
        ("manufacturing_weight", -1.0, "env.manufacturing_weight must be >= 0 and finite"),
        ("manufacturing_weight", math.inf, "env.manufacturing_weight must be >= 0 and finite"),
        ("manufacturing_weight", math.nan, "env.manufacturing_weight must be >= 0 and finite"),
        ("torque_penalty_weight", -0.1, "env.torque_penalty_weight must be >= 0 and finite"),
        ("torque_limit", 0.0, "env.torque_limit must be > 0 N m, or inf for no cap"),
        ("torque_limit", math.nan, "env.torque_limit must be > 0 N m, or inf for no cap"),
    ],
)
def test_a_bad_value_is_a_one_line_error(capsys, option, bad, message):
    with pytest.raises(ConfigError, match=message) as e:
        TrainConfig(task="crawler", env={option: bad, **({"torque_limit": 50.0} if option != "torque_limit" else {})})
    assert len(str(e.value).splitlines()) == 1
    with pytest.raises(ValueError, match=message.removeprefix("env.")):
        envs_mjx.make("crawler", **{option: bad})
    assert main(["train", "crawler", "--set", f"env.{option}={bad}"]) == 2
    err = capsys.readouterr().err.strip()
    assert f"env.{option} must be" in err and len(err.splitlines()) == 1, err


def test_a_torque_penalty_needs_a_cap():
    with pytest.raises(ConfigError, match="env.torque_penalty_weight needs a finite env.torque_limit"):
        TrainConfig(task="crawler", env={"torque_penalty_weight": 0.1})
    with pytest.raises(ValueError, match="torque_penalty_weight needs a finite torque_limit"):
        envs_mjx.make("crawler", torque_penalty_weight=0.1)
    assert TrainConfig(task="crawler", env={"torque_penalty_weight": 0.1, "torque_limit": 50}).env.torque_limit == 50.0


def _two_envs_batch():
    """A [T=10, B=2] batch of 2 design steps + control steps: env 0 two episodes (lengths 2 and 2), env 1 one."""
    stage = np.array([[0, 0], [1, 1], [2, 2], [2, 2], [0, 2], [1, 2], [2, 2], [2, 2], [0, 0], [0, 0]])
    done = np.zeros((10, 2), bool)
    done[3, 0] = done[7, 0] = done[7, 1] = True
    valid = np.ones((10, 2), bool)
    valid[8:] = False
    rng = np.random.default_rng(2)
    reward = np.where(stage == 2, rng.normal(size=(10, 2)), 0.0)
    leader = rng.normal(size=(10, 2))  # any step may carry a leader-only term (manufacturing: the attribute step)
    return stage, done, valid, reward, leader


def test_the_episode_table_adds_the_leader_terms_to_the_design_return_only():
    stage, done, valid, reward, leader = _two_envs_batch()
    kw = dict(num_design=2, capacity=4, num_samples=2, max_control_steps=6)
    args = [jnp.asarray(x) for x in (stage, done, valid, reward, reward, np.ones((10, 2, 3), bool))]
    off = episodes.complete_episodes(*args, jnp.zeros((2,), jnp.uint32), **kw)
    on = episodes.complete_episodes(*args, jnp.zeros((2,), jnp.uint32), **kw, leader_reward=jnp.asarray(leader))
    # episodes: env 0 steps 0-3 and 4-7, env 1 steps 0-7 (control steps 2-7)
    want_leader = [leader[0:4, 0].sum(), leader[4:8, 0].sum(), leader[0:8, 1].sum()]
    want_ret = [reward[0:4, 0].sum(), reward[4:8, 0].sum(), reward[0:8, 1].sum()]
    np.testing.assert_allclose(np.asarray(off.ret)[:3], want_ret, rtol=1e-6)
    np.testing.assert_allclose(np.asarray(on.ret - off.ret)[:3], want_leader, rtol=1e-5, atol=1e-6)
    np.testing.assert_array_equal(on.raw_ret, off.raw_ret)  # the logged execution return: control rewards alone
    np.testing.assert_array_equal(on.length, off.length)


def test_the_presets_expand_to_the_papers_runs(monkeypatch, tmp_path, capsys):
    want = {
        "manufacturability": [
            ("crawler", m, {"env": {"manufacturing_weight": c}}) for c in (0.0, 1.0, 10.0) for m in ("sppo", "bodygen")
        ],
        "torque-limit": [
            ("crawler", m, {"env": {"torque_limit": 50.0, "torque_penalty_weight": c}})
            for c in (0.01, 0.1)
            for m in ("sppo", "bodygen")
        ],
    }
    import experiments.run

    for name, runs in want.items():
        assert presets.expand(name, "crawler") == runs
        trained = []
        monkeypatch.setattr(
            experiments.run, "train_run", lambda cfg, out, seeds, **kw: trained.append((cfg, out, seeds))
        )
        assert main(["train", "crawler", "--preset", name, "--base", "smoke", "--out", str(tmp_path / name)]) == 0
        assert [(c.task, c.method, c.env.as_dict()) for c, _, _ in trained] == [(t, m, e["env"]) for t, m, e in runs]
        assert all(seeds == list(range(7)) for _, _, seeds in trained)
        assert [out for _, out, _ in trained] == [str(tmp_path / name / run_tag(*r)) for r in runs]
    capsys.readouterr()
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    assert "experiment:manufacturability" in out and "experiment:torque-limit" in out


def _fake_run(root, method, env, finals):
    """A run directory with a config of env options ``env`` and per seed two evaluations, the last one ``finals``."""
    path = root / f"crawler-{method}-{'-'.join(f'{k}={v}' for k, v in env.items())}"
    path.mkdir()
    cfg = TrainConfig(task="crawler", method=method, env=env)
    meta = {"config": cfg.to_dict(), "seeds": list(range(len(finals))), "task": "crawler", "method": method}
    (path / "config.json").write_text(json.dumps(meta))
    rows = []
    for seed, final in enumerate(finals):
        for u, scale in ((1, 0.5), (2, 1.0)):
            row = {"update": u, "seed": seed, "transitions": 1000.0 * u, "train/episode_return": 1.0}
            rows.append({**row, **{k: scale * v for k, v in final.items()}})
    (path / "metrics.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    return str(path)


def test_the_report_renders_both_tables_in_the_papers_layout(tmp_path):
    def man(ret, n, m):
        return {"eval/episode_return": ret, "eval/num_bodies": n, "eval/total_mass": m}

    def tq(ret, v):
        return {"eval/episode_return": ret, "eval/return_torque_violation": v}

    lim = {"torque_limit": 50.0}
    runs = [
        _fake_run(tmp_path, "sppo", {"manufacturing_weight": 0.0}, [man(1000.0, 10, 1.5), man(1200.0, 14, 1.9)]),
        _fake_run(tmp_path, "bodygen", {"manufacturing_weight": 10.0}, [man(500.0, 7, 0.8)]),
        _fake_run(tmp_path, "sppo", {**lim, "torque_penalty_weight": 0.01}, [tq(900.0, -2000.0), tq(700.0, -4000.0)]),
    ]
    out = report.make_report(runs, str(tmp_path / "rep"), note="fake runs")
    rep = tmp_path / "rep"
    assert out["manufacturability"] == [str(rep / "crawler_manufacturability.md")]
    assert out["torque"] == [str(rep / "crawler_torque.md")]

    lines = (rep / "crawler_manufacturability.md").read_text().splitlines()
    assert "**fake runs**" in lines
    head = next(x for x in lines if x.startswith("| c |")).split(" | ")
    assert head[1:5] == ["performance sppo (ours)", "sppo (paper)", "performance bodygen (ours)", "bodygen (paper)"]
    assert head[5] == "complexity sppo (ours)" and head[9] == "material cost sppo (ours)"
    row = {x.split(" | ")[0]: x.split(" | ")[1:] for x in lines if x.startswith("| ") and x[2].isdigit()}
    assert list(row) == ["| 0", "| 1", "| 10"]  # the paper's coefficients, in its order
    assert row["| 0"][:4] == ["1100.00 ± 100.00 (2)", "11047.90 ± 126.20", "not run", "9098.72 ± 558.26"]
    assert row["| 0"][4] == "12.00 ± 2.00 (2)" and row["| 0"][8] == "1.70 ± 0.20 (2)"
    assert row["| 10"][2] == "500.00 ± 0.00 (1)" and row["| 10"][6] == "7.00 ± 0.00 (1)"
    assert row["| 10"][11] == "0.93 ± 0.10 |" and row["| 1"][0] == "not run"

    lines = (rep / "crawler_torque.md").read_text().splitlines()
    row = {x.split(" | ")[0]: x.split(" | ")[1:] for x in lines if x.startswith("| 0.")}
    assert list(row) == ["| 0.01", "| 0.1"]
    assert row["| 0.01"][:2] == ["800.00 ± 100.00 (2)", "7893.42 ± 84.62"]
    assert row["| 0.01"][4:6] == ["3000.00 ± 1000.00 (2)", "20210.50 ± 6503.22"]  # the penalty's magnitude
    assert row["| 0.1"][0] == "not run" and row["| 0.1"][7] == "899.35 ± 49.40 |"
    js = json.loads((rep / "crawler_torque.json").read_text())
    assert js["ours"]["0.01"]["sppo"]["violation penalty"]["per_seed"] == [2000.0, 4000.0]
    assert js["paper"]["0.1"]["bodygen"] == {"performance": [3121.8, 54.03], "violation penalty": [899.35, 49.4]}
