"""`tools/compare_runs.py`: the A/B's means, standard errors and differences from run folders' metrics."""

import json
import math

import compare_runs as cr
import pytest


def _run(path, curves, final=None):
    path.mkdir()
    with open(path / "metrics.jsonl", "w") as fh:
        for seed, values in enumerate(curves):
            for u, v in enumerate(values, 1):
                fh.write(json.dumps({"update": u, "seed": seed, "train/episode_return": v, "other": 1}) + "\n")
            fh.write(json.dumps({"update": len(values), "seed": seed, "eval/episode_return": 0.0}) + "\n")
    if final is not None:
        (path / "summary.json").write_text(json.dumps({"final_eval_return": final}))
    return str(path)


def test_means_errors_and_the_difference_from_the_first_run(tmp_path):
    a = _run(tmp_path / "a", [[0, 0, 2, 4], [0, 0, 4, 6]], final=[1.0, 3.0])
    b = _run(tmp_path / "b", [[0, 0, 1, 1], [0, 0, 1, 3]], final=[0.0, 0.0])
    res = cr.compare([a, b], last=2)
    ra, rb = res["runs"][a], res["runs"][b]
    assert ra["last"] == {0: 3.0, 1: 5.0} and ra["first"] == {0: 0.0, 1: 0.0}
    assert ra["last_mean_se"] == pytest.approx((4.0, 1.0))  # sd sqrt(2) over sqrt(2) seeds
    assert rb["last_mean_se"] == pytest.approx((1.5, 0.5))
    assert rb["last_difference"] == pytest.approx((-2.5, math.hypot(1.0, 0.5)))
    assert rb["final_eval_difference"] == pytest.approx((-2.0, 1.0))
    assert "last_difference" not in ra
    assert "| 2 | 4 |" in cr.markdown(res)


def test_not_a_run_or_no_such_metric_is_a_usage_error(tmp_path, capsys):
    with pytest.raises(SystemExit):
        cr.main([str(tmp_path)])
    assert "no metrics.jsonl" in capsys.readouterr().err
    run = _run(tmp_path / "r", [[1.0]])
    with pytest.raises(SystemExit):
        cr.main([run, "--key", "update/none"])
    assert "no 'update/none'" in capsys.readouterr().err
