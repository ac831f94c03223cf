"""`tools/gpu/layout_check.py`: the networks' gradients and JVP on the padded layout, the packed list and tiles
agree (the tool's own check, which a broken layout fails), and bad options are one-line usage errors."""

import pytest
from gpu import layout_check as lc


def test_every_layout_gives_the_padded_results():
    res = lc.main(["--states", "12", "--real", "9", "--list-tokens", "10", "--tile-tokens", "16", "--repeats", "1"])
    assert len(res["times"]) == 9
    assert all(v["ms"] > 0 for v in res["times"].values())
    assert max(res["errors"].values()) < 1e-3, res["errors"]
    assert res["errors"]["tiles 16 policy_jvp"] < 1e-5


def test_too_few_rows_per_state_is_caught_by_the_comparison():
    # 9 real nodes per state in a list of 6 rows per state overflows: the networks give NaN, never close values
    res = lc.main(["--states", "8", "--real", "9", "--list-tokens", "6", "--layouts", "padded,list", "--repeats", "1"])
    assert not res["errors"]["list 6 policy_grad"] < 1e-3


@pytest.mark.parametrize("argv", [["--layouts", "padded,rows"], ["--layouts", ","], ["--real", "30"]])
def test_bad_options_are_usage_errors(argv, capsys):
    with pytest.raises(SystemExit):
        lc.main(argv)
    assert "error:" in capsys.readouterr().err
