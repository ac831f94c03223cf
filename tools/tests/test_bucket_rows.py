"""`tools/bucket_rows.py`: the rows per state and the bucket each token layout takes on a minibatch's designs."""

import json

import bucket_rows as br
import numpy as np
import pytest


def _states(counts, n=29):
    return np.arange(n)[None, :] < np.asarray(counts)[:, None]


def test_thirteen_node_states_pair_up_in_tiles_and_take_the_sixteen_row_bucket():
    r = br.minibatch_rows(_states([13] * 64), (14, 20), (16, 22))
    assert r["mean_real_nodes"] == 13 and r["list_statistic"] == 13 and r["list_bucket"] == 14
    assert r["tile_rows"] == r["state_order_rows"] == (31 * 32 + 26) / 64  # two per tile, the last tile's end
    assert r["power_of_two_rows"] == 16 and r["tiles_statistic"] == 16 and r["tiles_bucket"] == 16
    big = br.minibatch_rows(_states([17] * 64), (14, 20), (16, 22))  # one per tile: past every tiles bucket
    assert big["list_bucket"] == 20 and big["tiles_bucket"] == 29 and big["power_of_two_rows"] == 32


def test_the_folded_order_pairs_designs_that_state_order_cannot():
    r = br.minibatch_rows(_states([17, 16, 15, 14] * 16), (14, 20), (16, 22))
    assert r["state_order_rows"] == (32 * 32 + 14) / 64  # 17 | 16 15 | 14 17 | 16 15 | ... | 14: 33 tiles
    # folded: 17 14 | 17 14 | ... | 16 15 | 16 15: 32 tiles, the last one of 31 rows
    assert r["tile_rows"] == (31 * 32 + 31) / 64 and r["tiles_statistic"] == 16 and r["tiles_bucket"] == 16


def test_power_of_two_blocks_and_added_nodes():
    assert br.power_of_two_rows(np.array([5, 9, 0, 17]), 32) == 64 / 4  # 8 + 16 + 32 rows, two tiles
    mask = np.array([[True, False, True, False, False], [True, True, True, True, False]])
    np.testing.assert_array_equal(
        br.add_nodes(mask, 2), [[True, True, True, True, False], [True, True, True, True, True]]
    )
    np.testing.assert_array_equal(br.add_nodes(mask, 0), mask)


@pytest.mark.parametrize(
    "bad, message",
    [(["--envs", "0"], "--envs must be >= 1"), (["--tile-buckets", "16,x"], "--tile-buckets must be comma-separated")],
)
def test_bad_options_are_one_line_usage_errors(bad, message, capsys):
    with pytest.raises(SystemExit) as e:
        br.main(bad)
    assert e.value.code == 2 and message in capsys.readouterr().err


def test_a_smoke_rollout_gives_each_update_its_statistics(tmp_path):
    out = tmp_path / "rows.json"
    args = ["--preset", "smoke", "--envs", "4", "--updates", "1", "--minibatches", "2", "--add-nodes", "1"]
    assert br.main([*args, "--out", str(out)]) == 0
    (u,) = json.loads(out.read_text())["updates"]
    mean, lo, hi = u["mean_min_max"]["mean_real_nodes"]
    assert u["transitions"] > 0 and 2 <= lo <= mean <= hi  # the root and its added node at least
    assert u["mean_min_max"]["tiles_statistic"][0] >= u["mean_min_max"]["list_statistic"][0]
    assert u["mean_min_max"]["state_order_rows"][0] >= u["mean_min_max"]["tile_rows"][0] >= mean
