"""Morphology priors (the paper's appendix, Table morph-prior; docs/algorithm.md, morphology priors): the leader
networks and design critics move from a Crawler run to a Pusher run, the critics' input rows column by column; a
prior that does not fit, or a bad prior option, is a one-line error; the steps to threshold, the `morph-prior`
preset and its `sppo report` table."""

import json

import jax
import numpy as np
import pytest

from envs_mjx.types import ObsSpec
from experiments import presets, report
from experiments import prior as ep
from experiments.cli import main, run_tag
from experiments.rundir import RunError
from sppo_jax import checkpoint as ckpt
from sppo_jax import networks as nets
from sppo_jax import prior as sp
from sppo_jax.config import ConfigError, TrainConfig

CRAWLER, PUSHER, GLIDER = ObsSpec(29, 4, 13), ObsSpec(29, 4, 17), ObsSpec(9, 3, 5)


def _params(spec, seed):
    """(leader, follower, critic) of the networks of ``spec`` at seed ``seed``'s initialisation."""
    return nets.init_params(nets.make_networks(spec, -0.5), jax.random.PRNGKey(seed))


def _flat(tree):
    return {jax.tree_util.keystr(p): np.asarray(x) for p, x in jax.tree_util.tree_flatten_with_path(tree)[0]}


@pytest.fixture(scope="module")
def crawler_to_pusher():
    """(crawler params, pusher params, transplanted trees, mapped paths)."""
    src, dst = _params(CRAWLER, 1), _params(PUSHER, 2)
    prior = _flat({"leader": src[0], "critic": src[2]})
    new, mapped = sp.transplant({"leader": dst[0], "critic": dst[2]}, prior, (CRAWLER, "ant"), (PUSHER, "pusher"))
    return src, dst, new, mapped


def test_the_leader_and_design_critics_come_from_the_prior(crawler_to_pusher):
    src, dst, new, mapped = crawler_to_pusher
    kernel = "['transformer']['input_proj']['kernel']"
    assert mapped == [f"['critic']['{n}']{kernel}" for n in ("skeleton", "attribute")]
    got, want = _flat({"leader": new["leader"], "critic": new["critic"]}), _flat({"leader": src[0], "critic": src[2]})
    fresh = _flat({"critic": dst[2]})
    for k, v in got.items():
        if k.startswith("['critic']['control']"):
            np.testing.assert_array_equal(v, fresh[k])  # the control critic stays this run's
        elif k not in mapped:
            np.testing.assert_array_equal(v, want[k])  # policies read [depth | design]: 9 columns in both
    for k in mapped:  # crawler row: depth 0-3, sim 4-16 (joint angle, velocity 15, 16), design 17-21
        rows = got[k]
        assert rows.shape == (26, 64) and want[k].shape == (22, 64)
        np.testing.assert_array_equal(rows[0:15], want[k][0:15])  # depth, height, quaternion, velocities
        np.testing.assert_array_equal(rows[15:19], 0.0)  # the pusher's cube offset (3) and its zero column
        np.testing.assert_array_equal(rows[19:21], want[k][15:17])  # joint angle and velocity
        np.testing.assert_array_equal(rows[21:26], want[k][17:22])  # design


def test_the_mapped_design_critic_values_a_pusher_state_as_the_prior_its_crawler_columns(crawler_to_pusher):
    src, _, new, _ = crawler_to_pusher
    rng = np.random.default_rng(0)
    rows = rng.normal(size=(3, 29, 26)).astype(np.float32)
    mask, index = rng.random((3, 29)) < 0.7, rng.integers(0, 256, (3, 29)).astype(np.int32)
    mask[:, 0] = True
    crawler_rows = rows[..., np.r_[0:15, 19:26]]  # the same state without the cube columns
    critic = nets.make_networks(PUSHER, -0.5).critic
    for stage in ("skeleton", "attribute"):
        v_new = critic.apply({"params": new["critic"][stage]}, rows, mask, index)
        v_prior = critic.apply({"params": src[2][stage]}, crawler_rows, mask, index)
        np.testing.assert_allclose(v_new, v_prior, rtol=1e-5, atol=1e-6)


def test_a_prior_that_does_not_fit_names_the_parameter(crawler_to_pusher):
    src, dst = _params(GLIDER, 1), crawler_to_pusher[0]
    prior = _flat({"leader": src[0], "critic": src[2]})
    with pytest.raises(sp.PriorError) as e:  # the glider's walker rows have no named sim columns
        sp.transplant({"leader": dst[0], "critic": dst[2]}, prior, (GLIDER, "walker"), (CRAWLER, "ant"))
    msg = str(e.value)
    assert "['critic']['skeleton']['transformer']['input_proj']['kernel'] is [13, 64]" in msg, msg
    assert "needs [22, 64]" in msg and len(msg.splitlines()) == 1
    assert sp.spec_of_params(prior) == ObsSpec(0, 3, 5)


# ------------------------------------------------------------------------------------------------- run directories


def _prior_run(root, name="crawler-sppo", method="sppo", seeds=(0, 1), evals=(1.0, 3.0), learner=True):
    """A prior run directory: config.json, metrics.jsonl with each seed's evaluation, a learner file of
    crawler-shaped leader and critic parameters, seed i's all equal to i."""
    path = root / name
    path.mkdir()
    cfg = TrainConfig(task="crawler", method=method)
    meta = {"config": cfg.to_dict(), "seeds": list(seeds), "task": "crawler", "method": method}
    (path / "config.json").write_text(json.dumps(meta))
    rows = [{"update": 1, "seed": s, "transitions": 100.0, "eval/episode_return": e} for s, e in zip(seeds, evals)]
    (path / "metrics.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    if learner:
        leader, _, critic = jax.eval_shape(lambda: _params(CRAWLER, 0))
        shapes = _flat(jax.tree.map(lambda x: np.zeros(x.shape, x.dtype), {"leader": leader, "critic": critic}))
        arrays = {k: np.stack([np.full(v.shape, float(s), v.dtype) for s in seeds]) for k, v in shapes.items()}
        ckpt.write_learner_arrays(str(path / "learner.npz"), arrays, {"update": 7, "task": "crawler"})
    return str(path)


def _pusher(prior, **kw):
    return TrainConfig(task="pusher", method=kw.pop("method", "sppo"), morph_prior=prior, **kw)


def test_the_prior_is_the_best_seed_unless_one_is_named(tmp_path):
    path = _prior_run(tmp_path)
    p = ep.resolve(_pusher(path), str(tmp_path / "new"))
    assert (p.task, p.method, p.seed, p.update, p.chosen_by) == ("crawler", "sppo", 1, 7, "best final evaluation")
    assert ep.resolve(_pusher(path, morph_prior_seed=0), str(tmp_path / "new")).seed == 0
    assert ep.resolve(_pusher(path, method="ppo-decoupled"), str(tmp_path / "new")).seed == 1  # one family
    one = ep.prior_params(p)
    assert all(np.all(a == 1.0) for a in one.values())  # seed 1's slice
    assert (
        "['leader']['skeleton']['action_logits']['kernel']" in one and "['critic']['control']['mlp_0']['bias']" in one
    )
    assert ep.best_seed([{"seed": 4, "eval/episode_return": None}], [4, 5]) == (4, "first seed (no evaluation logged)")
    record = p.record(["x"])
    assert record["run"] == path and record["seed"] == 1 and record["mapped"] == ["x"]


@pytest.mark.parametrize(
    "case, match",
    [
        ("missing", r"morph_prior: run directory .*nowhere does not exist"),
        ("not-a-run", r"morph_prior: .* is not a run directory \(no config.json\)"),
        ("method", r"was trained with 'bodygen'; a sppo run needs a prior of sppo, ppo-decoupled"),
        ("no-learner", r"has no learner.npz"),
        ("seed", r"morph_prior_seed 5 is not a seed of .*; its seeds: \[0, 1\]"),
        ("own", r"is the new run's own directory"),
    ],
)
def test_a_bad_prior_is_a_one_line_error(tmp_path, case, match):
    (tmp_path / "empty").mkdir()
    path = {  # built only for its case
        "missing": lambda: str(tmp_path / "nowhere"),
        "not-a-run": lambda: str(tmp_path / "empty"),
        "method": lambda: _prior_run(tmp_path, method="bodygen"),
        "no-learner": lambda: _prior_run(tmp_path, learner=False),
        "seed": lambda: _prior_run(tmp_path),
        "own": lambda: _prior_run(tmp_path),
    }[case]()
    cfg = _pusher(path, morph_prior_seed=5 if case == "seed" else None)
    with pytest.raises(RunError, match=match) as e:
        ep.resolve(cfg, path if case == "own" else str(tmp_path / "new"))
    assert len(str(e.value).splitlines()) == 1


def test_bad_prior_options_are_one_line_errors(tmp_path, capsys):
    for kw, match in (
        ({"morph_prior": " "}, "morph_prior must be a run directory, or none"),
        ({"morph_prior_seed": 1}, "morph_prior_seed needs morph_prior"),
        ({"morph_prior": "x", "morph_prior_seed": -1}, "morph_prior_seed must be an integer >= 0"),
        ({"morph_prior": 3}, "morph_prior must be a string or none"),
    ):
        with pytest.raises(ConfigError, match=match):
            TrainConfig(task="pusher", **kw)
    for argv in (
        ["train", "pusher", "--morph-prior", str(tmp_path / "nowhere")],
        ["train", "crawler", "--preset", "morph-prior", "--morph-prior", str(tmp_path)],
        ["train", "--resume", str(tmp_path), "--morph-prior", str(tmp_path)],
    ):
        assert main(argv) == 2
        err = capsys.readouterr().err.strip()
        assert err.startswith("sppo: error: ") and len(err.splitlines()) == 1, err
    assert not (tmp_path / "nowhere").exists()


# ------------------------------------------------------------------------------------------------- preset and report


def test_steps_to_threshold_is_the_first_evaluation_reaching_it():
    rows = [
        {"seed": 0, "transitions": 1e6, "eval/episode_return": 2400.0},
        {"seed": 0, "transitions": 2e6, "train/episode_return": 9999.0},  # training returns do not count
        {"seed": 0, "transitions": 3e6, "eval/episode_return": 2500.0},
        {"seed": 0, "transitions": 4e6, "eval/episode_return": 2000.0},
        {"seed": 1, "transitions": 1e6, "eval/episode_return": 100.0},
        {"seed": 2, "transitions": 5e5, "eval/episode_return": 2600.0},
    ]
    assert report.steps_to_threshold(rows, 2500.0) == {0: 3e6, 1: None, 2: 5e5}


def test_the_morph_prior_preset_expands_to_the_papers_runs(monkeypatch, tmp_path, capsys):
    want = [
        ("crawler", "sppo", {}),
        ("crawler", "bodygen", {}),
        ("pusher", "sppo", {}),
        ("pusher", "bodygen", {}),
        ("pusher", "sppo", {"morph_prior": "crawler-sppo"}),
        ("pusher", "bodygen", {"morph_prior": "crawler-bodygen"}),
    ]
    assert presets.expand("morph-prior", "crawler") == want
    import experiments.run

    trained = []
    monkeypatch.setattr(experiments.run, "train_run", lambda cfg, out, seeds, **kw: trained.append((cfg, out, seeds)))
    assert main(["train", "crawler", "--preset", "morph-prior", "--base", "smoke", "--out", str(tmp_path)]) == 0
    assert [(c.task, c.method) for c, _, _ in trained] == [(t, m) for t, m, _ in want]
    assert [c.morph_prior for c, _, _ in trained] == [None] * 4 + [
        str(tmp_path / "crawler-sppo"),
        str(tmp_path / "crawler-bodygen"),
    ]
    assert [out for _, out, _ in trained][:2] == [str(tmp_path / "crawler-sppo"), str(tmp_path / "crawler-bodygen")]
    assert trained[4][1] == str(tmp_path / "pusher-sppo-morph_prior=crawler-sppo") == str(tmp_path / run_tag(*want[4]))
    assert all(seeds == list(range(7)) for _, _, seeds in trained)
    capsys.readouterr()
    assert main(["list"]) == 0 and "experiment:morph-prior" in capsys.readouterr().out


def _fake_pusher_run(root, name, method, prior, curves):
    """A pusher run directory as `sppo train` writes it; per seed an evaluation curve [(transitions, return)]."""
    path = root / name
    path.mkdir()
    cfg = TrainConfig(task="pusher", method=method, morph_prior=prior)
    meta = {"config": cfg.to_dict(), "seeds": list(range(len(curves))), "task": "pusher", "method": method}
    (path / "config.json").write_text(json.dumps(meta))
    rows = [
        {"update": u + 1, "seed": s, "transitions": t, "train/episode_return": v, "eval/episode_return": v}
        for s, curve in enumerate(curves)
        for u, (t, v) in enumerate(curve)
    ]
    (path / "metrics.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    return str(path)


def test_the_report_renders_the_morph_prior_table_in_the_papers_layout(tmp_path):
    runs = [
        _fake_pusher_run(
            tmp_path,
            "a",
            "sppo",
            "crawler-sppo",
            [[(1e6, 1000.0), (4e6, 2600.0), (8e6, 4000.0)], [(1e6, 2500.0), (8e6, 5000.0)]],
        ),
        _fake_pusher_run(tmp_path, "b", "sppo", None, [[(1e6, 1000.0), (8e6, 2000.0)]]),
        _fake_pusher_run(tmp_path, "c", "bodygen", None, [[(2e6, 2700.0), (8e6, 3000.0)], [(8e6, 100.0)]]),
    ]
    out = report.make_report(runs, str(tmp_path / "rep"), note="fake runs")
    assert out["morph_prior"] == [str(tmp_path / "rep" / "pusher_morph_prior.md")]
    lines = (tmp_path / "rep" / "pusher_morph_prior.md").read_text().splitlines()
    assert "**fake runs**" in lines
    head = next(x for x in lines if x.startswith("| condition |")).split(" | ")[1:]
    assert head == [
        "performance sppo (ours)",
        "sppo (paper)",
        "performance bodygen (ours)",
        "bodygen (paper)",
        "steps to threshold sppo (ours)",
        "sppo (paper)",
        "steps to threshold bodygen (ours)",
        "bodygen (paper) |",
    ]
    row = {x.split(" | ")[0]: x.split(" | ")[1:] for x in lines if x.startswith("| with")}
    assert list(row) == ["| with prior", "| without prior"]
    assert row["| with prior"] == [
        "4500.00 ± 500.00 (2)",
        "4822.59 ± 114.32",
        "not run",
        "4575.52 ± 112.78",
        "2.5M ± 1.5M (2/2)",  # seeds at 4M and 1M steps
        "~8M",
        "not run",
        "~9M |",
    ]
    assert row["| without prior"] == [
        "2000.00 ± 0.00 (1)",
        "3462.77 ± 368.09",
        "1550.00 ± 1450.00 (2)",
        "2779.95 ± 509.18",
        "not reached (0/1)",
        "~32M",
        "2.0M ± 0.0M (1/2)",
        "~44M |",
    ]
    js = json.loads((tmp_path / "rep" / "pusher_morph_prior.json").read_text())
    assert js["threshold"] == 2500.0 and js["ours"]["with prior"]["sppo"]["steps"]["per_seed"] == [4e6, 1e6]
    assert js["paper"]["without prior"]["bodygen"] == {"performance": [2779.95, 509.18], "steps_to_threshold": 44e6}
    # without any run from a prior there is no morph-prior table
    assert report.make_report(runs[1:], str(tmp_path / "rep2"))["morph_prior"] == []


def test_the_named_sim_columns_are_the_bodies_sim_features():
    from envs_mjx.tasks import SIM_COLUMNS, SIM_DIMS

    assert {b: len(c) for b, c in SIM_COLUMNS.items()} == {b: SIM_DIMS[b] for b in ("ant", "stair", "pusher")}
    ant, pusher = SIM_COLUMNS["ant"], SIM_COLUMNS["pusher"]  # the pusher: the ant's root row, cube offset, zero
    assert pusher[:11] == ant[:11] and pusher[-2:] == ant[-2:] == ("joint_angle", "joint_velocity")
