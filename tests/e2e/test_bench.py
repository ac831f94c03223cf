"""`sppo bench` and run bookkeeping that needs no device: the top-level keys derived from the measured parts, the
bench configs of both branches, compile-time and result merging, the output folder, divergence detection."""

import json
import math
import os

import numpy as np
import pytest

from experiments import bench
from experiments.bench import bench_configs


def test_summarize_derives_the_issue_keys():
    per = {"transitions_per_update": 50_000, "seconds_per_update": 2.0, "jit_s": 100.0, "transitions_per_s": 25_000}
    res = {
        "num_envs": 2048,
        "physics": {"fast": [{"num_envs": 2048, "steps_per_s": 100_000.0, "jit_s": 1.0}], "paper": []},
        "train": {"sppo": per, "bodygen": {**per, "seconds_per_update": 1.6, "transitions_per_s": 31_250}},
        "seeds7": {**per, "seconds_per_update": 5.0},
    }
    out = bench.summarize(res)
    assert out["fast_run_seconds"] == 100.0 + 1000 * 2.0
    assert out["paper_run_seconds"] is None  # not measured: never invented
    assert math.isclose(out["seed7_time_ratio"], 2.5) and math.isclose(out["sppo_over_bodygen"], 1.25)
    assert math.isclose(out["sppo_fraction_of_physics"], 0.25)
    res.update(out, task="crawler", device="test", batch={"num_envs": 2048, "unroll_length": 25})
    assert "not measured" in bench.markdown(res)
    # a method beyond sppo and bodygen gets its own row; an unknown one is refused before anything compiles
    res["train"]["transform2act"] = {**per, "transitions_per_s": 12_345}
    res.update(bench.summarize(res))
    assert res["train_steps_per_s"]["transform2act"] == 12_345
    assert "| (c) train transform2act, transitions/s | 12,345 |" in bench.markdown(res)
    bench._check_parts(("train",), ("sppo", "transform2act"))
    with pytest.raises(KeyError, match="valid: sppo, bodygen"):
        bench._check_parts(("train",), ("nope",))


def test_bench_configs_are_valid_for_cpu_and_gpu():
    """Every configuration the bench trains with is a valid TrainConfig, on both branches (the GPU branch once
    failed on the device with a KeyError that a CPU run could not show)."""
    from sppo_jax.config import TrainConfig

    for small in (True, False):
        sizes, batch, fast, paper, big = bench_configs(small)
        assert sizes and batch["num_envs"] in sizes
        for ov in (fast, paper, big):
            cfg = TrainConfig(task="crawler", **{**ov, "updates_per_chunk": 1, "num_updates": 10}).validate()
            assert cfg.num_envs * cfg.unroll_length >= (512 if small else 50_000)
        assert big["num_envs"] == 4 * batch["num_envs"] and big["physics"] == fast["physics"]
        assert fast["physics"]["integrator"] == "Euler" and paper["physics"] == {}


def test_first_nonfinite_names_the_earliest_diverged_seed_and_update():
    from experiments.run import first_nonfinite

    ok = np.ones((3, 4))
    assert first_nonfinite(ok, [0, 5, 7], 10) is None
    bad = ok.copy()
    bad[2, 1] = np.nan  # seed 7 at update 12
    bad[1, 3] = np.inf  # seed 5 later, at update 14
    assert first_nonfinite(bad, [0, 5, 7], 10) == {"seed": 7, "update": 12}


def test_the_buckets_an_update_ran_at_come_from_its_tokens_per_state_metrics():
    metrics = {
        "update/follower_tokens_per_state": np.array([[16.0, 22.0]]),  # [seeds, updates]
        "update/leader_tokens_per_state": np.array([[16.0, 16.0]]),
        "update/cg_iterations": np.array([[9.0, 9.0]]),
        "train/valid_transitions": np.array([[512.0, 512.0]]),
    }
    assert bench.bucket_tokens(metrics) == {"follower_tokens_per_state": 19.0, "leader_tokens_per_state": 16.0}
    assert bench.bucket_tokens({"update/cg_iterations": np.ones(2)}) == {}  # buckets off


def test_compile_times_of_a_compile_only_bench_replace_the_cached_jit_times():
    """`sppo bench --compile-times`: the cold compile of a `--compile-only` bench (run beside other jobs to fill the
    compilation cache) replaces the cache-loaded first-call time in the run-time extrapolation and `jit_seconds`;
    entries of another batch size or task are never matched."""
    per = {
        "num_envs": 2048,
        "transitions_per_update": 50_000,
        "seconds_per_update": 2.0,
        "jit_s": 10.0,
        "transitions_per_s": 25_000,
    }
    res = {
        "task": "crawler",
        "num_envs": 2048,
        "physics": {
            "fast": [
                {"num_envs": 2048, "steps_per_s": 1e5, "jit_s": 1.0},
                {"num_envs": 8192, "steps_per_s": 2e5, "jit_s": 1.0},
            ],
            "paper": [],
        },
        "train": {"sppo": dict(per), "bodygen": dict(per)},
        "train_big": {"sppo": {**per, "num_envs": 8192}},
    }
    compiled = [
        {
            "task": "crawler",
            "compile_only": True,
            "physics": {"fast": [{"num_envs": 8192, "compile_s": 7.0}]},
            "train": {"sppo": {"num_envs": 2048, "compile_s": 150.0}},
            "train_big": {"sppo": {"num_envs": 4096, "compile_s": 99.0}},
        },  # another batch: not this entry
        {"task": "stepper", "compile_only": True, "train": {"bodygen": {"num_envs": 2048, "compile_s": 1.0}}},
    ]
    assert bench.summarize(res)["jit_seconds_source"] == "first call in this process"
    assert bench.merge_compile_times(res, compiled) == 2
    assert res["physics"]["fast"][1]["compile_s"] == 7.0 and "compile_s" not in res["physics"]["fast"][0]
    assert "compile_s" not in res["train"]["bodygen"] and "compile_s" not in res["train_big"]["sppo"]
    out = bench.summarize(res)
    assert out["jit_seconds"] == 150.0 and out["jit_seconds_source"].startswith("cold compile")
    assert out["fast_run_seconds"] == 150.0 + 1000 * 2.0


def test_bench_set_overrides_every_part_and_a_bad_one_is_a_one_line_error(tmp_path, capsys):
    """`sppo bench --set`: the overrides reach every part's configuration (nested physics keys merge), are recorded
    in the header and bench.md, and a bad key or value stops the bench before anything compiles."""
    import jax

    from experiments import cli

    sets = ["node_buckets=none", "physics.solver_iterations=2"]
    for cfg in bench_configs(False)[1:]:
        out = bench._with_sets(cfg, sets, "crawler")
        assert out["node_buckets"] is None and out["physics"]["solver_iterations"] == 2
        assert {k: v for k, v in out["physics"].items() if k != "solver_iterations"} == {
            k: v for k, v in cfg.get("physics", {}).items() if k != "solver_iterations"
        }
    head = bench._bench_header("crawler", jax.devices()[0], bench_configs(True)[1], ("train",), False, sets)
    assert head["overrides"] == sets
    res = {**head, **bench.summarize(head)}
    assert "overrides: node_buckets=none, physics.solver_iterations=2" in bench.markdown(res)
    base = ["bench", "--quick", "--parts", "cost", "--out", str(tmp_path / "b.json")]
    assert cli.main([*base, "--set", "nonsense=1"]) == 2
    assert "unknown override key 'nonsense'" in capsys.readouterr().err
    assert cli.main([*base, "--set", "node_buckets=[0]"]) == 2
    assert "--set: node_buckets must be" in capsys.readouterr().err
    assert not (tmp_path / "b.json").exists()


def test_bench_cli_rejects_compile_times_that_are_not_compile_only_results(tmp_path, capsys):
    from experiments import cli

    bad = tmp_path / "bench.json"
    bad.write_text('{"task": "crawler", "compile_only": false}')
    assert cli.main(["bench", "--quick", "--compile-times", str(bad), "--out", str(tmp_path / "b.json")]) == 2
    assert "not the output of `sppo bench --compile-only`" in capsys.readouterr().err
    assert (
        cli.main(
            ["bench", "--quick", "--compile-times", str(tmp_path / "missing.json"), "--out", str(tmp_path / "b.json")]
        )
        == 2
    )
    assert "cannot read" in capsys.readouterr().err


def test_compile_only_bench_compiles_without_timing(tmp_path):
    """The `--compile-only` branch (the GPU warm-up) on a tiny physics part: compile seconds, no rates."""
    res = bench.run_bench(
        task="crawler", num_envs=[2], quick=True, parts=["physics"], log=lambda m: None, compile_only=True
    )
    assert res["compile_only"] and "physics_steps_per_s" not in res
    rows = res["physics"]["fast"] + res["physics"]["paper"]
    assert len(rows) == 2 and all(r["compile_s"] > 0 and "steps_per_s" not in r for r in rows)


def _timed(parts, **kw):
    base = {
        "device": "NVIDIA H100 80GB HBM3",
        "platform": "gpu",
        "task": "crawler",
        "host": "vm",
        "num_envs": 2048,
        "batch": {"num_envs": 2048, "unroll_length": 25},
        "versions": {"jax": "0.10.0"},
        "compile_only": False,
        "parts": parts,
    }
    return {**base, **kw}


def test_merged_benches_of_one_machine_give_the_summary_of_all_their_parts(tmp_path, capsys):
    """`sppo bench --merge`: a bench split over several GPU commands (train in one, seeds + paper in the next)
    becomes one bench.json whose ratios use numbers from both; a part measured twice keeps the later numbers."""
    from experiments import cli

    per = lambda s: {
        "num_envs": 2048,
        "transitions_per_update": 51_200,
        "seconds_per_update": s,  # noqa: E731
        "jit_s": 50.0,
        "transitions_per_s": 51_200 / s,
    }
    first = _timed(
        ["physics", "train"],
        physics={"fast": [{"num_envs": 2048, "steps_per_s": 1e5, "jit_s": 7.0}]},
        train={"sppo": per(3.0), "bodygen": per(4.0)},
        peak_memory_bytes=8e9,
    )
    second = _timed(
        ["train", "seeds", "paper", "big"],
        train={"sppo": per(2.0)},
        seeds7=per(14.0),
        train_paper_physics=per(6.0),
        peak_memory_bytes=36e9,
    )
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    a.write_text(json.dumps(first))
    b.write_text(json.dumps(second))
    out = tmp_path / "bench.json"
    assert cli.main(["bench", "--merge", str(a), str(b), "--out", str(out)]) == 0
    res = json.loads(out.read_text())
    assert res["parts"] == ["physics", "train", "seeds", "paper"]
    assert res["train"]["bodygen"]["seconds_per_update"] == 4.0  # from the first file
    assert res["train"]["sppo"]["seconds_per_update"] == 2.0  # measured again in the second: the later one
    assert res["seed7_time_ratio"] == 7.0 and res["sppo_over_bodygen"] == 0.5
    assert res["peak_memory_bytes"] == 36e9
    assert [m["file"] for m in res["merged_from"]] == ["a.json", "b.json"]
    assert res["merged_from"][1]["parts"] == ["train", "seeds", "paper"]  # measured, not asked for ("big")
    assert (tmp_path / "bench.md").read_text().count("7.00") == 1


def test_the_big_batch_part_of_each_method_merges_per_method_and_gives_its_own_ratios(tmp_path):
    """`--parts big`: sppo and bodygen at 4x the paper batch, each its own entry; merged from two calls (sppo in
    one, bodygen in the next) the summary has both rates, their time ratio and sppo's share of the raw physics
    rate at that batch (the physics row of 8192 envs, not the paper batch's)."""
    from experiments import bench as bench_mod
    from experiments import cli

    per = lambda s: {
        "num_envs": 8192,
        "transitions_per_update": 204_800,
        "seconds_per_update": s,  # noqa: E731
        "jit_s": 90.0,
        "transitions_per_s": 204_800 / s,
    }
    phys = {
        "fast": [
            {"num_envs": 2048, "steps_per_s": 1e5, "jit_s": 7.0},
            {"num_envs": 8192, "steps_per_s": 2.048e5, "jit_s": 7.0},
        ]
    }
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    a.write_text(json.dumps(_timed(["physics", "big"], physics=phys, train_big={"sppo": per(4.0)})))
    b.write_text(json.dumps(_timed(["big"], train_big={"bodygen": per(3.2)})))
    out = tmp_path / "bench.json"
    assert cli.main(["bench", "--merge", str(a), str(b), "--out", str(out)]) == 0
    res = json.loads(out.read_text())
    assert set(res["train_big"]) == {"sppo", "bodygen"}
    assert res["train_steps_per_s_big"] == {"sppo": 51_200.0, "bodygen": 64_000.0}
    assert res["sppo_over_bodygen_big"] == 1.25
    assert res["sppo_fraction_of_physics_big"] == 0.25  # 51,200 / 204,800: the 8192-env physics row
    md = (tmp_path / "bench.md").read_text()
    assert "train bodygen at 8192 envs, transitions/s | 64,000" in md and "big batch | 1.25" in md
    assert bench_mod.summarize(_timed(["big"], train_big={"sppo": per(4.0)}))["sppo_fraction_of_physics_big"] is None


def test_bench_merge_refuses_results_of_another_machine_or_compile_only_ones(tmp_path, capsys):
    from experiments import bench as bench_mod
    from experiments import cli

    a = tmp_path / "a.json"
    a.write_text(json.dumps(_timed(["rollout"])))
    other = tmp_path / "h200.json"
    other.write_text(json.dumps(_timed(["train"], device="NVIDIA H200")))
    assert cli.main(["bench", "--merge", str(a), str(other), "--out", str(tmp_path / "m.json")]) == 2
    assert "differs from a.json in 'device'" in capsys.readouterr().err
    cublas = tmp_path / "cublas.json"  # same card, other XLA flags: not comparable either
    cublas.write_text(json.dumps(_timed(["train"], xla_flags="--xla_gpu_enable_triton_gemm=false")))
    assert cli.main(["bench", "--merge", str(a), str(cublas), "--out", str(tmp_path / "m.json")]) == 2
    assert "in 'xla_flags'" in capsys.readouterr().err
    co = tmp_path / "co.json"
    co.write_text(json.dumps(_timed(["train"], compile_only=True)))
    assert cli.main(["bench", "--merge", str(a), str(co), "--out", str(tmp_path / "m.json")]) == 2
    assert "not the output of a timed" in capsys.readouterr().err
    assert cli.main(["bench", "--merge", str(a), "--compile-only", "--out", str(tmp_path / "m.json")]) == 2
    assert not (tmp_path / "m.json").exists()
    with pytest.raises(ValueError, match="nothing to merge"):
        bench_mod.merge_results({})


def test_bench_writes_into_the_folder_it_is_given_and_by_default_outside_the_source_tree(tmp_path):
    """`--out DIR` gets DIR/bench.json and DIR/bench.md; a `.json` name keeps its `.md` beside it; the default
    folder is the git-ignored `runs/bench`."""
    from experiments import cli

    assert cli.build_parser().parse_args(["bench"]).out == "runs/bench"
    assert bench.output_paths("runs/bench") == ("runs/bench/bench.json", "runs/bench/bench.md")
    assert bench.output_paths("/tmp/warm/physics.json") == ("/tmp/warm/physics.json", "/tmp/warm/physics.md")
    a = tmp_path / "a.json"
    a.write_text(json.dumps(_timed(["rollout"], rollout={"num_envs": 2048, "transitions_per_s": 1e5, "jit_s": 7.0})))
    out = tmp_path / "some" / "folder"
    assert cli.main(["bench", "--merge", str(a), "--out", str(out)]) == 0
    assert sorted(os.listdir(out)) == ["bench.json", "bench.md"]
    assert json.loads((out / "bench.json").read_text())["rollout_steps_per_s"] == 1e5


def test_bench_cost_part_models_the_learning_phase_without_running_it(tmp_path):
    """`sppo bench --parts cost --quick`: the smoke batch's sppo learning phase compiled (never run) into bytes,
    FLOPs and kernels per update, with the loop bodies' run counts that the config implies."""
    from experiments import cli

    out = tmp_path / "cost"
    args = ["bench", "--parts", "cost", "--quick", "--methods", "sppo", "--cg-iterations", "3", "--out", str(out)]
    assert cli.main(args) == 0
    res = json.loads((out / "bench.json").read_text())
    c = res["cost"]["sppo"]
    smoke = bench_configs(True)[2]
    epochs, mb = smoke["num_epochs"], smoke["minibatch_size"]
    loops = c["loops"]
    assert loops["follower_minibatch"]["runs"] == epochs * (smoke["num_envs"] * smoke["unroll_length"] // mb)
    assert loops["cg"]["runs"] == 3 * loops["leader_minibatch"]["runs"]
    assert 0 < loops["leader_minibatch"]["outside_cg"]["bytes"] < loops["leader_minibatch"]["per_run"]["bytes"]
    parts = sum(v["total"]["bytes"] for k, v in loops.items() if k != "cg")
    assert parts <= c["bytes_per_update"] <= 1.2 * parts  # the loop bodies are nearly all of it
    assert res["cost"]["bytes_per_update"] == c["bytes_per_update"] and c["assumptions"]["cg_iterations"] == 3
    md = (out / "bench.md").read_text()
    assert "| one CG iteration | " in md and "**learning phase**" in md
    with pytest.raises(SystemExit, match="2"):  # argparse's one-line usage error
        cli.main(["bench", "--parts", "cost", "--cg-iterations", "0", "--out", str(out)])
    with pytest.raises(SystemExit, match="2"):
        cli.main(["bench", "--parts", "cost", "--leader-episodes", "-1", "--out", str(out)])
    big = ["bench", "--parts", "cost", "--quick", "--methods", "sppo", "--leader-episodes", "99999", "--out", str(out)]
    assert cli.main(big) == 2  # before anything is compiled
