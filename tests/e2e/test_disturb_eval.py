"""`sppo eval RUN --disturb` on a tiny initialised run: one entry per level and seed in eval_disturb.json, merged
across calls, and `sppo report` tabulates them (docs/cli.md, sppo eval --disturb)."""

import json

from experiments.cli import main


def test_eval_disturb_writes_one_entry_per_level_and_seed_and_the_report_reads_them(tiny_config, tmp_path, capsys):
    from experiments.run import run_meta, seed_keys
    from experiments.rundir import RunDir, write_json
    from sppo_jax import sharding
    from sppo_jax.train import make_train

    run = tmp_path / "run"
    tr = make_train(tiny_config(eval_envs=1))
    rd = RunDir(str(run))
    rd.create(False)
    seeds = [0, 1]
    meta = run_meta(tr, seeds, sharding.make_mesh(None))
    write_json(rd.config_path, meta)
    rd.save(0, tr.init_seeds(seed_keys(seeds)), meta)
    row = {"update": 0, "seed": 0, "transitions": 0.0, "train/episode_return": 0.0}
    (run / "metrics.jsonl").write_text(json.dumps(row) + "\n")

    assert main(["eval", str(run), "--disturb", "force=2"]) == 0
    assert "force=2: forward return" in capsys.readouterr().out
    entries = json.loads((run / "eval_disturb.json").read_text())["entries"]
    assert [(e["kind"], e["level"], e["seed"]) for e in entries] == [("force", 2.0, 0), ("force", 2.0, 1)]
    assert all("eval/return_forward" in e and e["episodes"] == 1 for e in entries)
    assert main(["eval", str(run), "--disturb", "force=2,x"]) == 2  # a bad level: one line, nothing written
    assert json.loads((run / "eval_disturb.json").read_text())["entries"] == entries

    assert main(["report", str(run), "--out", str(tmp_path / "rep")]) == 0
    md = (tmp_path / "rep" / "glider-regular_force.md").read_text()
    assert "| 2 N | " in md and "(2) | - | not run | - |" in md
