"""NGE and ESS on the CPU co-design sanity task (known-optimum; docs/algorithm.md, the evolutionary baselines): a
generation is one jitted program, and the best fitness rises within 4 generations of a population of 6 bodies x 2
envs. The task's return depends on the body alone, (1 + u) L(u) = L_max (1 - u^2) / 2 at the design value u
(`envs_mjx.tasks.optimum_return`), so a candidate's fitness is checked against that closed form too."""

import json
import os

import jax
import numpy as np
import pytest

from envs_mjx import tasks
from experiments import presets
from experiments.report import make_report
from experiments.run import train_run
from sppo_jax.config import TrainConfig
from sppo_jax.evolution import make_evolution

pytestmark = pytest.mark.xdist_group("evolution")  # one worker: the bench row below reuses the nge program

GENERATIONS = 4
EVO = dict(task="known-optimum", **presets.preset_overrides("evo-sanity"))


@pytest.mark.parametrize("method", ["nge", "ess"])
def test_best_fitness_rises_on_the_known_optimum(method, capsys):
    evo = make_evolution(TrainConfig(method=method, **EVO))
    state = jax.jit(evo.init)(jax.random.PRNGKey(0))  # as `experiments.run` seeds it
    best, mean = [], []
    for _ in range(GENERATIONS):
        morph = jax.device_get(state.morph)
        state, m = evo.jit_generation(state)
        best.append(float(m["evo/best_fitness"]))
        mean.append(float(m["evo/mean_fitness"]))
        # the scored bodies' fitness against the closed form (no control cost counted there: within 0.5)
        u = np.sin(np.asarray(morph.theta)[:, tasks.OPTIMUM_NODE, tasks.OPTIMUM_ATTR] * np.pi / 2)
        expected = tasks.optimum_return(evo.env.config, u)
        np.testing.assert_allclose(np.asarray(state.fitness), expected, atol=0.5)
    assert evo.jit_generation._cache_size() == 1  # one compiled program for every generation
    assert np.all(np.diff(best) >= -1e-5)  # elitism: the best body survives in its slot
    assert best[-1] > best[0] + 0.1, best
    with capsys.disabled():
        print(
            f"\n[{method}, known-optimum] best fitness per generation {np.round(best, 3).tolist()}, mean "
            f"{np.round(mean, 3).tolist()} (optimum {tasks.optimum_return(evo.env.config, 0.0):.1f})"
        )


def test_an_nge_run_writes_its_generations_and_reports_beside_the_paper(tmp_path):
    """`sppo train known-optimum --method nge --preset evo-sanity` through `train_run` (the programs of the test
    above): a metrics row per generation with the step in transitions, the best design, and `sppo report`'s table
    with the paper's NGE and ESS columns."""
    run = str(tmp_path / "known-optimum-nge")
    summary = train_run(TrainConfig(method="nge", **EVO), run, progress=False)
    with open(os.path.join(run, "metrics.jsonl")) as f:
        rows = [json.loads(line) for line in f]
    per_generation = 6 * 1 * 2 * 32  # P x updates x E x T
    assert [r["update"] for r in rows] == list(range(1, GENERATIONS + 1))
    assert [r["transitions"] for r in rows] == [per_generation * (g + 1) for g in range(GENERATIONS)]
    assert all(r["eval/episode_return"] == r["evo/best_fitness"] for r in rows)
    assert summary["final_eval_return"] == [rows[-1]["eval/episode_return"]]
    assert os.path.exists(os.path.join(run, "designs", "seed0.npz"))
    out = make_report([run], str(tmp_path / "report"))
    with open(out["markdown"]) as f:
        table = f.read()
    assert "nge (paper)" in table and "ess (paper)" in table


def test_the_bench_times_a_generation_as_an_update():
    """`sppo bench --parts train --methods nge --quick`'s row: a generation of the `evo-sanity` population (the
    program of the first test here), its transitions P x updates x E x T, per second."""
    from experiments import bench

    r = bench.evolution_rate("known-optimum", "nge", {}, small=True, repeats=1)
    assert r["population"] == 6 and r["transitions_per_update"] == 6 * 1 * 2 * 32
    assert r["seconds_per_update"] > 0 and r["jit_s"] > 0
    assert r["transitions_per_s"] == pytest.approx(r["transitions_per_update"] / r["seconds_per_update"])
