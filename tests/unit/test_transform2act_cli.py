"""Method transform2act in the launcher, the main-table experiment and the report (docs/cli.md; docs/algorithm.md,
the Transform2Act baseline)."""

import pytest

from experiments import presets, report
from experiments.cli import main
from sppo_jax.config import ConfigError, TrainConfig


def test_list_describes_every_method(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    methods = out.split("methods:\n")[1].splitlines()
    names = ["sppo", "bodygen", "ppo-decoupled", "transform2act", "nge", "ess"]
    assert [line.split()[0] for line in methods] == names
    assert "GNN" in methods[3]


def test_main_table_runs_transform2act_on_every_task_with_its_terrain_gamma():
    runs = presets.expand("main-table", "all")
    t2a = {t: extra for t, m, extra in runs if m == "transform2act"}
    assert sorted(t2a) == sorted(presets.PAPER_TASKS)
    assert t2a["terraincrosser"] == {"gamma": 0.999}
    assert all(extra == {} for t, extra in t2a.items() if t != "terraincrosser")
    assert len(runs) == len(presets.MAIN_TABLE_METHODS) * len(presets.PAPER_TASKS)


def test_results_table_shows_the_papers_transform2act_column():
    res = {"crawler": {"transform2act": {"mean": 10.0, "std": 1.0, "transitions": 2048}}}
    lines = report.results_markdown(res, ["transform2act"], [], None).splitlines()
    head = next(x for x in lines if x.startswith("| task |"))
    cells = head.strip("| ").split(" | ")
    assert cells == [
        "task",
        "transform2act (ours)",
        "sppo (paper)",
        "bodygen (paper)",
        "transform2act (paper)",
        "nge (paper)",
        "ess (paper)",
        "transitions",
    ]
    sep = next(x for x in lines if x.startswith("|---"))
    assert sep.count("|---") == len(cells)
    row = next(x for x in lines if x.startswith("| crawler |")).strip("| ").split(" | ")
    assert row[1:5] == ["10.00 ± 1.00", "11047.90 ± 126.20", "9098.72 ± 558.26", "3950.80 ± 268.43"]


def test_bfloat16_is_a_one_line_error_for_transform2act():
    with pytest.raises(ConfigError, match="compute_dtype must be 'float32' for method 'transform2act'"):
        TrainConfig(method="transform2act", compute_dtype="bfloat16")
