"""The `sppo` launcher without training: bad input is a one-line error with exit code 2, `--version` / `list`, the
progress bar or plain lines, and the metrics rows of a chunk."""

import numpy as np
import pytest

from experiments.cli import main

pytestmark = pytest.mark.xdist_group("cli")  # one smoke training shared by these tests


def _err(capsys, argv):
    code = main(argv)
    err = capsys.readouterr().err.strip()
    return code, err


@pytest.mark.parametrize(
    "argv, message",
    [
        (["train", "nosuchtask"], "unknown task 'nosuchtask'"),
        (["train", "crawler", "--method", "ppo2"], "unknown method 'ppo2'"),
        (["train", "crawler", "--preset", "huge"], "unknown preset 'huge'"),
        (["train", "crawler", "--set", "learning_rate=1"], "unknown override key 'learning_rate'"),
        (["train", "crawler", "--set", "num_envs=-4"], "num_envs must be >= 1"),
        (["train", "crawler", "--set", "lambda=-1"], "damping (lambda) must be >= 0"),
        (["train", "crawler", "--set", "clip=0"], "clip must be > 0"),
        (["train", "crawler", "--set", "env.max_control_steps=0"], "env.max_control_steps must be a positive"),
        (["train", "crawler", "--set", "physics.gravity=1"], "unknown physics option"),
        (["train", "crawler", "--seeds", "3-x"], "bad seeds"),
        (["train", "crawler", "--time-limit", "0"], "--time-limit must be > 0"),
        (
            ["train", "crawler", "--preset", "fast", "--set", "num_updates=25"],
            "num_updates (25) must be a multiple of updates_per_chunk (10)",
        ),
        (
            ["train", "crawler", "--preset", "smoke", "--set", "leader_episodes_cap=64"],
            "leader_episodes_cap (64) must be <= num_envs (8)",
        ),
        (["eval", "/nonexistent/run"], "does not exist"),
        (["eval", "/nonexistent/run", "--physics", "rk5"], "unknown preset 'rk5'"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(capsys, argv, message):
    code, err = _err(capsys, argv)
    assert code == 2
    assert message in err and len(err.splitlines()) == 1 and "Traceback" not in err, err


def test_version_and_list(capsys):
    with pytest.raises(SystemExit) as e:
        main(["--version"])
    assert e.value.code == 0 and "sppo-jax" in capsys.readouterr().out
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    for name in (
        "crawler",
        "stepper-hard",
        "pusher",
        "smoke",
        "paper",
        "gpu",
        "fast",
        "experiment:lambda-sweep",
        "experiment:clip-sweep",
        "experiment:horizon",
        "experiment:sid-only",
        "experiment:main-table",
    ):
        assert name in out, name


def test_progress_is_a_bar_on_a_terminal_and_lines_in_a_log(capsys, monkeypatch):
    """The progress of `sppo train`: one plain line per chunk where stdout is not a terminal (a log stays
    readable), a `tqdm` bar where it is; the run's other messages print through it either way."""
    from experiments.sinks import Progress

    lines = []
    with Progress("[crawler/sppo]", 0, 4, log=lines.append) as p:
        p.update(2, 2, rate=1234.0, eta=75.0, train_return=1.5, eval_return=None)
        p.log("a message")
    assert lines == [
        "[crawler/sppo] update     2/4      1234 transitions/s  train return      1.50  ETA 1m15s",
        "a message",
    ]
    monkeypatch.setattr("sys.stdout.isatty", lambda: True)
    with Progress("[crawler/sppo]", 1, 4) as p:
        assert p.bar is not None and p.bar.n == 1
        p.update(3, 2, rate=1234.0, eta=10.0, train_return=1.5, eval_return=2.5)
        assert p.bar.n == 3 and "eval 2.50" in p.bar.postfix
        p.log("a message")
    assert "a message" in capsys.readouterr().out
    with Progress("[crawler/sppo]", 0, 4, enabled=False) as p:
        p.update(2, 2, rate=1.0, eta=1.0, train_return=0.0, eval_return=None)
    assert capsys.readouterr().out == ""


def test_chunk_records_one_row_per_seed_and_update():
    """metrics.jsonl's rows of a chunk: seed-major, numbered after the chunk's start, NaN as null, the evaluation
    in the last update's row."""
    from experiments.sinks import Chunk

    m = {
        "params_checksum": np.ones((2, 3)),
        "train/valid_transitions": np.ones((2, 3)),
        "train/transitions": np.arange(6.0).reshape(2, 3),
        "train/episode_return": np.full((2, 3), np.nan),
    }
    rows = Chunk(m, 4, 2.0, evaluation={"eval/episode_return": np.array([1.0, 2.0])}).records([0, 5])
    assert [(r["seed"], r["update"]) for r in rows] == [(0, 5), (0, 6), (0, 7), (5, 5), (5, 6), (5, 7)]
    assert rows[4]["transitions"] == 4.0 and rows[4]["time/transitions_per_s"] == 3.0
    assert rows[0]["train/episode_return"] is None and "eval/episode_return" not in rows[4]
    assert [r.get("eval/episode_return") for r in rows if r["update"] == 7] == [1.0, 2.0]
