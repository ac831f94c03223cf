"""`sppo split`: a multi-seed run becomes one run directory per seed, and each, continued alone, trains its seed as
the vmapped run continued from the same learner file does (vmapped seeds are independent)."""

import json
import shutil

import numpy as np
import pytest

from experiments.cli import main
from experiments.run import train_run
from experiments.rundir import RunDir
from sppo_jax import checkpoint as ckpt


def _rows(path):
    return [json.loads(x) for x in open(path / "metrics.jsonl")]


@pytest.mark.timeout(1500)
def test_split_runs_continue_each_seed_as_the_vmapped_run(capsys, tmp_path, tiny_config):
    tiny = tiny_config(eval_interval=1)
    run = tmp_path / "runs" / "glider-sppo"
    quiet = lambda *a, **k: None  # noqa: E731
    train_run(tiny, str(run), seeds=[0, 1], time_limit_s=1e-6, log=quiet)  # stopped after update 1
    assert ckpt.read_learner_meta(str(run / "learner.npz"))["update"] == 1

    # the reference: the 2-seed run continued from its learner file (fresh Adam, reset envs), as a split is
    together = tmp_path / "together"
    shutil.copytree(run, together)
    shutil.rmtree(together / "checkpoints")
    ref = train_run(tiny, str(together), seeds=[0, 1], resume=True, log=quiet)

    assert main(["split", str(run)]) == 0
    out = capsys.readouterr().out
    one = tmp_path / "runs" / "glider-sppo-seed1"
    assert f"split: {one}" in out and "sppo train --resume" in out
    meta = json.load(open(one / "config.json"))
    assert meta["seeds"] == [1] and meta["split_from"] == {"run": "glider-sppo", "seeds": [0, 1], "update": 1}
    assert [(r["seed"], r["update"]) for r in _rows(one)] == [(1, 1)]
    before = json.load(open(run / "summary.json"))
    s = json.load(open(one / "summary.json"))
    assert s["seeds"] == [1] and s["params_checksum"] == before["params_checksum"][1:]
    assert s["final_eval_return"] == before["final_eval_return"][1:] and "transitions_per_s" not in s
    assert sorted(p.name for p in (one / "designs").iterdir()) == ["seed1.json", "seed1.npz", "seed1.xml"]
    assert RunDir(str(one)).resume_source() == ("learner", 1)

    assert main(["train", "--resume", str(one), "--set", "num_updates=2"]) == 0
    alone = json.load(open(one / "summary.json"))
    assert alone["updates"] == 2 and alone["learner_resumes"] == [1] and alone["calls"] == 2
    np.testing.assert_allclose(alone["params_checksum"], ref["params_checksum"][1:], rtol=1e-5)
    last = {k: v for k, v in _rows(one)[-1].items() if k.startswith(("train/", "eval/", "leader/"))}
    want = [r for r in _rows(together) if r["seed"] == 1][-1]
    assert last, "no metrics to compare"
    for k, v in last.items():
        if isinstance(v, float) and np.isfinite(v):
            np.testing.assert_allclose(v, want[k], rtol=1e-3, atol=1e-5, err_msg=k)

    # `sppo report` pools the splits of one method like the seeds of one run
    zero = tmp_path / "runs" / "glider-sppo-seed0"
    assert main(["report", str(zero), str(one), "--out", str(tmp_path / "rep")]) == 0
    rep = json.load(open(tmp_path / "rep" / "glider-regular.json"))["methods"]["sppo"]
    per_update = tiny.num_envs * tiny.unroll_length
    assert rep["seeds"] == 2 and rep["transitions"] == 2 * per_update
    assert rep["seed_transitions"] == [per_update, 2 * per_update]  # seed 0 left at update 1, seed 1 continued
    assert f"| {per_update:,}, {2 * per_update:,} |" in (tmp_path / "rep" / "glider-regular.md").read_text()

    # bad input: a one-seed run, and splits that would be overwritten
    code = main(["split", str(one)])
    assert code == 2 and "nothing to split" in capsys.readouterr().err
    code = main(["split", str(run)])
    assert code == 2 and "already holds a run" in capsys.readouterr().err
    assert main(["split", str(run), "--force"]) == 0
    assert _rows(one) == [r for r in _rows(run) if r["seed"] == 1]  # the continued split was replaced
