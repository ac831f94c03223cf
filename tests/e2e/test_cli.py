"""The `sppo` launcher end to end on the smoke preset (train -> eval -> export -> render -> report -> resume) and
its one-line errors for bad input (exit code 2, no traceback)."""

import json
import os
import re
import shutil
import subprocess
import sys

import mujoco
import numpy as np
import pytest

from experiments.cli import main

pytestmark = pytest.mark.xdist_group("cli")  # one smoke training shared by these tests


# the smoke preset, shortened: every update is the smoke preset's program (shared through the compile cache)
SMOKE = ["--preset", "smoke", "--set", "num_updates=4", "--set", "eval_interval=2"]


def _sppo(*argv):
    """Run the CLI in a subprocess, as a user would; returns (exit code, stdout, stderr)."""
    p = subprocess.run(
        [sys.executable, "-m", "experiments.cli", *argv],
        capture_output=True,
        text=True,
        timeout=900,
        cwd=os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
    )
    return p.returncode, p.stdout, p.stderr


@pytest.fixture(scope="module")
def smoke_run(tmp_path_factory):
    out = str(tmp_path_factory.mktemp("runs") / "smoke")
    code, stdout, stderr = _sppo("train", "crawler", *SMOKE, "--checkpoint-every", "2", "--out", out)
    assert code == 0, stderr[-3000:]
    return out, stdout


@pytest.fixture(scope="module")
def stopped_run(tmp_path_factory):
    """The smoke run stopped by --time-limit after its first update (checkpoint and learner file at update 1), in
    this process; tests continue copies of it."""
    out = str(tmp_path_factory.mktemp("runs") / "stopped")
    assert main(["train", "crawler", *SMOKE, "--checkpoint-every", "2", "--time-limit", "1e-4", "--out", out]) == 0
    return out


@pytest.mark.timeout(1200)  # includes the smoke_run fixture: a cold compile of the smoke programs
def test_train_writes_a_complete_run_directory(smoke_run):
    out, stdout = smoke_run
    assert "update     4/4" in stdout and "transitions/s" in stdout  # the progress line
    meta = json.load(open(os.path.join(out, "config.json")))
    assert meta["task"] == "crawler" and meta["method"] == "sppo" and meta["seeds"] == [0]
    assert meta["versions"]["jax"] and meta["versions"]["mujoco"] == "3.17.0"
    rows = [json.loads(x) for x in open(os.path.join(out, "metrics.jsonl"))]
    assert [r["update"] for r in rows] == [1, 2, 3, 4]
    for key in ("transitions", "train/episode_return", "design/num_bodies", "params_checksum", "time/chunk_s"):
        assert key in rows[-1], key
    assert rows[1]["transitions"] == 2 * 8 * 64
    assert np.isfinite(rows[-1]["eval/episode_return"]) and "eval/episode_return" in rows[1]
    assert len(set(r["params_checksum"] for r in rows)) == 4, "parameters change every update"
    assert os.listdir(os.path.join(out, "tb")), "TensorBoard events"
    assert sorted(os.listdir(os.path.join(out, "checkpoints")))[-1] == "4"
    mujoco.MjModel.from_xml_path(os.path.join(out, "designs", "seed0.xml"))


def _main(capsys, argv):
    """Run the CLI in this process (its programs stay traced for the next command); returns (exit code, stdout)."""
    capsys.readouterr()
    code = main(argv)
    return code, capsys.readouterr().out


@pytest.mark.timeout(1200)  # three evaluation programs (deterministic, sampled, RK4) compile here
def test_eval_export_render_report(capsys, smoke_run, tmp_path):
    """eval, export and render in this process, as a notebook would call them; report in a subprocess (the
    subprocess path of every command is the same `main`)."""
    out, _ = smoke_run
    code, stdout = _main(capsys, ["eval", out, "--episodes", "2"])
    assert code == 0
    ev = json.load(open(os.path.join(out, "eval.json")))
    assert ev["update"] == 4 and np.isfinite(ev["eval/episode_return"][0]) and ev["sampled"] == "none"
    code, stdout = _main(capsys, ["eval", out, "--episodes", "2", "--sample", "design"])  # sampled designs
    assert code == 0 and "(sampled designs, mean controls)" in stdout, stdout
    ev_s = json.load(open(os.path.join(out, "eval_sampled_design.json")))
    assert ev_s["sampled"] == "design" and np.isfinite(ev_s["eval/episode_return"][0])
    assert json.load(open(os.path.join(out, "eval.json"))) == ev, "the deterministic evaluation stays"
    # the same learner in other physics: the smoke run trained with Euler, `paper` is RK4 (which preset's engine
    # options replace the run's: test_eval_physics_swaps_the_engine_and_keeps_the_runs_other_physics)
    code, stdout = _main(capsys, ["eval", out, "--episodes", "2", "--physics", "paper"])
    ev_p = json.load(open(os.path.join(out, "eval_physics_paper.json")))
    assert code == 0 and " in paper physics" in stdout
    assert ev_p["physics"] == {"integrator": "RK4", "solver_iterations": 10, "ls_iterations": 10}
    assert ev_p["trained_physics"]["integrator"] == "Euler" and ev["physics"]["integrator"] == "Euler"
    assert np.isfinite(ev_p["eval/episode_return"][0])
    assert ev_p["eval/episode_return"] != ev["eval/episode_return"], "RK4 steps the same actions elsewhere"

    exp = tmp_path / "export"
    code, stdout = _main(capsys, ["export", out, "--out", str(exp), "--width", "320", "--height", "240"])
    assert code == 0
    m = mujoco.MjModel.from_xml_path(str(exp / "design.xml"))  # the exported MJCF loads in MuJoCo
    d = json.load(open(exp / "design.json"))
    assert d["task"] == "crawler" and d["num_bodies"] == len(d["bodies"]) and m.nbody >= d["num_bodies"]
    assert (exp / "design.png").stat().st_size > 1000

    video = tmp_path / "rollout.mp4"
    code, stdout = _main(
        capsys, ["render", out, "--out", str(video), "--steps", "12", "--width", "160", "--height", "120"]
    )
    assert code == 0
    frames = int(re.search(r"rendered (\d+) frames", stdout).group(1))
    assert 1 <= frames <= 12 and video.stat().st_size > 1000, stdout  # the episode may end before 12 steps

    rep = tmp_path / "report"
    code, stdout, stderr = _sppo("report", out, "--out", str(rep), "--note", "smoke test")
    assert code == 0, stderr[-3000:]
    res = json.load(open(rep / "results.json"))
    assert "crawler" in json.dumps(res) and (rep / "results.md").exists()
    task = json.load(open(rep / "crawler.json"))  # the per-task file of the results issue
    assert task["task"] == "crawler" and task["device"] and task["note"] == "smoke test"
    sppo = task["methods"]["sppo"]
    assert len(sppo["final_return"]) == 1 and sppo["transitions"] == 4 * 8 * 64 and sppo["wall_clock_s"] > 0
    assert task["paper"]["sppo"]["mean"] == 11047.90 and "smoke test" in (rep / "crawler.md").read_text()
    assert any(f.endswith(".png") for f in os.listdir(rep))
    assert sppo["designs"] == ["crawler_sppo_seed0.png"] and (rep / "crawler_sppo_seed0.png").stat().st_size > 1000
    assert "crawler_sppo_seed0.png" in (rep / "crawler.md").read_text()


def test_resume_continues_bit_identically(smoke_run, stopped_run, tmp_path):
    """4 updates in one go vs a run stopped by --time-limit after its first update + resume to 4: the same
    parameters (CPU is deterministic)."""
    out, _ = smoke_run
    half = str(tmp_path / "half")
    shutil.copytree(stopped_run, half)
    stopped = json.load(open(os.path.join(half, "summary.json")))
    assert stopped["stopped_early"] and stopped["updates"] == 1, stopped
    first = [json.loads(x) for x in open(os.path.join(half, "metrics.jsonl"))]
    assert "eval/episode_return" in first[-1], "a time-limited stop evaluates its final state"
    assert main(["train", "--resume", half, "--set", "num_updates=4", "--checkpoint-every", "2"]) == 0
    full = json.load(open(os.path.join(out, "summary.json")))
    resumed = json.load(open(os.path.join(half, "summary.json")))
    assert "stopped_early" not in resumed
    assert resumed["updates"] == 4
    assert resumed["params_checksum"] == full["params_checksum"]
    rows = [json.loads(x) for x in open(os.path.join(half, "metrics.jsonl"))]
    assert [r["update"] for r in rows] == [1, 2, 3, 4]
    # the wall-clock of a run is that of all its calls; `sppo report` reports it
    assert resumed["calls"] == 2
    assert len(stopped["devices"]) == 1 and resumed["devices"] == stopped["devices"] * 2  # each call's device
    assert resumed["wall_clock_total_s"] == pytest.approx(stopped["wall_clock_s"] + resumed["wall_clock_s"])
    # each call reports its first chunk's seconds (compile and run) and the set-up before it
    assert resumed["jit_s"] > 0 and resumed["init_s"] > 0 and stopped["jit_s"] > 0
    # a killed call's updates logged again after a resume from an older checkpoint: the report keeps the last
    with open(os.path.join(half, "metrics.jsonl"), "a") as f:
        f.write(json.dumps({**rows[-1], "eval/episode_return": 1234.5}) + "\n")
    rep = tmp_path / "report"
    assert main(["report", half, "--out", str(rep)]) == 0
    sppo = json.load(open(rep / "crawler.json"))["methods"]["sppo"]
    assert sppo["final_return"] == [1234.5] and sppo["transitions"] == 4 * 8 * 64
    assert sppo["wall_clock_s"] == pytest.approx(resumed["wall_clock_total_s"])


def test_report_compares_runs_of_unequal_length_at_a_common_budget(smoke_run, tmp_path):
    """A second method's run stopped after 3 of the 4 updates (its records: the smoke run's, cut and relabelled):
    the report puts both at 3 updates' transitions, the last evaluation at or before them (update 2) and the
    training return there; a summary from before per-call devices is reported as such."""
    out, _ = smoke_run
    short = tmp_path / "short"
    shutil.copytree(out, short, ignore=shutil.ignore_patterns("checkpoints", "tb"))
    meta = json.load(open(short / "config.json"))
    json.dump({**meta, "method": "bodygen"}, open(short / "config.json", "w"))
    rows = [json.loads(x) for x in open(out + "/metrics.jsonl")]
    with open(short / "metrics.jsonl", "w") as f:
        f.writelines(json.dumps(r) + "\n" for r in rows[:3])
    summary = json.load(open(short / "summary.json"))
    summary.pop("devices")
    json.dump({**summary, "calls": 2}, open(short / "summary.json", "w"))
    assert main(["report", out, str(short), "--out", str(tmp_path / "rep")]) == 0
    task = json.load(open(tmp_path / "rep" / "crawler.json"))
    common = task["common_budget"]
    assert common["transitions"] == 3 * 8 * 64
    for m in ("sppo", "bodygen"):  # the same records up to update 3: the same numbers for both
        c = common["methods"][m]
        assert c["eval_transitions"] == [2 * 8 * 64] and c["eval_return"] == [rows[1]["eval/episode_return"]]
        train = [r.get("train/episode_return") for r in rows[:3] if r.get("train/episode_return") is not None]
        assert c["train_return"] == train[-1:]
    assert task["methods"]["sppo"]["transitions"] == 4 * 8 * 64  # the final table keeps each run's own length
    assert task["device"] == f"{meta['device']}; the device of 1 later call(s) not recorded"
    assert "At a common budget, 1,536 transitions" in (tmp_path / "rep" / "crawler.md").read_text()


def _key_data(x):
    """A state leaf as numbers: a typed PRNG key as its raw key data, any other array as itself."""
    import jax

    return jax.random.key_data(x) if jax.dtypes.issubdtype(x.dtype, jax.dtypes.prng_key) else x


def test_resume_from_the_learner_file_alone(capsys, stopped_run, tmp_path):
    """A run folder whose checkpoints stayed on another machine (a GPU session): `eval` and `--resume` start from
    learner.npz, with the checkpoint's parameters, normalisers and rng, and fresh optimiser states."""
    import jax

    from experiments.run import load_run
    from experiments.rundir import RunDir
    from sppo_jax import checkpoint as ckpt

    out = stopped_run  # at update 1
    moved = tmp_path / "moved"
    shutil.copytree(out, moved)
    shutil.rmtree(moved / "checkpoints")
    assert ckpt.read_learner_meta(str(moved / "learner.npz"))["update"] == 1
    trainer, from_learner, seeds, _ = load_run(str(moved))
    _, from_ckpt, _, _ = load_run(out)
    assert RunDir(str(moved)).resume_source() == ("learner", 1) and RunDir(out).resume_source() == ("checkpoint", 1)
    for f in ckpt.LEARNER_FIELDS:
        for a, b in zip(jax.tree.leaves(getattr(from_learner, f)), jax.tree.leaves(getattr(from_ckpt, f))):
            np.testing.assert_array_equal(_key_data(a), _key_data(b))
    fresh = jax.vmap(trainer.learner.init_opt_states)(from_ckpt.leader, from_ckpt.follower, from_ckpt.critic)
    for a, b in zip(jax.tree.leaves(from_learner.opt), jax.tree.leaves(fresh)):
        np.testing.assert_array_equal(a, b)
    assert any(np.any(np.asarray(x) != 0) for x in jax.tree.leaves(from_ckpt.opt)), "the checkpoint has moments"

    capsys.readouterr()
    assert main(["train", "--resume", str(moved), "--set", "num_updates=4", "--checkpoint-every", "2"]) == 0
    summary = json.load(open(moved / "summary.json"))
    assert summary["updates"] == 4 and summary["learner_resumes"] == [1] and summary["calls"] == 2
    # the smoke preset's lagged envs restart: a 106-step episode needs 2 updates of 64 steps to reach the leader
    assert summary["pipeline_refill"] == [[2, 3]]
    assert "warning: the envs restart from the initial body, so updates 2-3" in capsys.readouterr().out
    assert [json.loads(x)["update"] for x in open(moved / "metrics.jsonl")] == [1, 2, 3, 4]
    assert ckpt.read_learner_meta(str(moved / "learner.npz"))["update"] == 4
    assert RunDir(str(moved)).resume_source() == ("checkpoint", 4)  # a full checkpoint again, on this machine
    assert main(["report", str(moved), "--out", str(tmp_path / "rep")]) == 0  # the report says where
    assert json.load(open(tmp_path / "rep" / "crawler.json"))["methods"]["sppo"]["learner_resumes"] == [1]
    assert "after update 1" in (tmp_path / "rep" / "crawler.md").read_text()

    # a corrupt learner file where no checkpoint is: a one-line error
    shutil.rmtree(moved / "checkpoints")
    (moved / "learner.npz").write_bytes(b"garbage")
    code, err = _err(capsys, ["train", "--resume", str(moved), "--set", "num_updates=8"])
    assert code == 2 and "learner.npz is unreadable" in err and "is not a learner file" in err, err


def _err(capsys, argv):
    code = main(argv)
    err = capsys.readouterr().err.strip()
    return code, err


def test_bad_run_directories(capsys, smoke_run, tmp_path):
    out, _ = smoke_run
    # not a run directory / corrupt config
    empty = tmp_path / "empty"
    empty.mkdir()
    code, err = _err(capsys, ["eval", str(empty)])
    assert code == 2 and "not a run directory" in err
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "config.json").write_text("{not json")
    code, err = _err(capsys, ["eval", str(bad)])
    assert code == 2 and "corrupt" in err
    # a checkpoint of another task
    other = tmp_path / "other"
    shutil.copytree(out, other)
    meta = json.load(open(other / "config.json"))
    meta["config"]["task"] = "cheetah"
    json.dump(meta, open(other / "config.json", "w"))
    code, err = _err(capsys, ["eval", str(other)])
    assert code == 2 and "is for task 'crawler', not 'cheetah'" in err
    # a corrupt checkpoint
    broken = tmp_path / "broken"
    shutil.copytree(out, broken)
    ck = broken / "checkpoints" / "4" / "state"
    for root, _, files in os.walk(ck):
        for f in files:
            if not f.startswith("_"):
                open(os.path.join(root, f), "wb").write(b"garbage")
    code, err = _err(capsys, ["eval", str(broken)])
    assert code == 2 and "cannot restore checkpoint" in err and "Traceback" not in err
    # a corrupt saved design: `sppo report` names the file
    (broken / "designs" / "seed0.npz").write_bytes(b"garbage")
    code, err = _err(capsys, ["report", str(broken), "--out", str(tmp_path / "rep")])
    assert code == 2 and "seed0.npz is not a saved design" in err and "Traceback" not in err, err
    # nothing is overwritten without --force
    code, err = _err(capsys, ["train", "crawler", "--out", out])
    assert code == 2 and "already holds a run" in err
    # the subprocess path: exit code 2, one line, no traceback
    code, stdout, stderr = _sppo("train", "walker")
    assert code == 2 and stderr.strip().count("\n") == 0 and "unknown task 'walker'" in stderr


def test_eval_physics_swaps_the_engine_and_keeps_the_runs_other_physics():
    """`sppo eval --physics P`: the preset's engine options replace the run's, its other overrides stay."""
    from experiments.presets import physics_of

    trained = {"integrator": "Euler", "solver_iterations": 4, "ls_iterations": 4, "geom_margin": 0.02}
    assert physics_of("paper", trained) == {"geom_margin": 0.02}  # the template's own RK4 10/10
    assert physics_of("fast", {"geom_margin": 0.02}) == {**trained}
    assert physics_of("fast") == {"integrator": "Euler", "solver_iterations": 4, "ls_iterations": 4}
    with pytest.raises(KeyError, match="unknown preset 'rk5'"):
        physics_of("rk5")
