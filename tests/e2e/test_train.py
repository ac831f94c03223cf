"""A tiny training run on CPU (the smoke preset) learns: its deterministic evaluation return rises clearly above
the untrained policy's, for Stackelberg PPO."""

import jax
import numpy as np
import pytest

from experiments import presets
from sppo_jax.config import TrainConfig
from sppo_jax.train import make_train, params_checksum

pytestmark = pytest.mark.xdist_group("cli")  # the smoke preset's programs, compiled once per worker


@pytest.mark.timeout(1200)  # compile-bound: ~5-7 min on a busy 2-core CPU
def test_smoke_run_learns(capsys):
    # the config of tests/test_cli.py's smoke runs (4 updates, evaluated every 2; this test steps the trainer
    # itself, 12 times): one process of the suite gets the same trainer back, its programs already traced
    cfg = TrainConfig(task="crawler", method="sppo", **presets.preset_overrides("smoke")).replace(
        num_updates=4, eval_interval=2
    )
    tr = make_train(cfg)
    st = tr.init_seeds(jax.vmap(jax.random.PRNGKey)(np.arange(1)))
    ev = lambda s: float(
        tr.jit_evaluate_seeds(s, jax.vmap(jax.random.PRNGKey)(np.arange(1) + 100))[  # noqa: E731
            "eval/episode_return"
        ][0]
    )
    start = ev(st)
    evals, train, checks = [], [], [float(jax.vmap(params_checksum)(st)[0])]
    for u in range(12):
        st, m = tr.jit_train_chunk_seeds(st)
        train.append(float(m["train/episode_return"][0, -1]))
        checks.append(float(m["params_checksum"][0, -1]))
        assert np.isfinite(m["update/control_value_loss"][0, -1]) and np.isfinite(m["update/design_value_loss"][0, -1])
        if u % 2 == 1:
            evals.append(ev(st))
    with capsys.disabled():
        print(
            f"\n[smoke crawler sppo] eval return: start {start:.2f} -> {[round(x, 2) for x in evals]}; "
            f"train return {[round(x, 2) for x in train]}"
        )
    assert len(set(checks)) == len(checks), "every update changes the parameters"
    late = np.mean(evals[len(evals) // 2 :])
    assert late > start + 2.0, (start, evals)
    assert np.nanmean(train[-4:]) > np.nanmean(train[:2]) + 2.0, train


def test_an_unjitted_init_state_can_be_donated(tiny_config):
    """`Trainer.init` called eagerly gives a state whose leaves own their buffers, so the donating
    `jit_train_chunk` accepts it (two leaves on one buffer: "donate the same buffer twice")."""
    tr = make_train(tiny_config())
    state = tr.init(jax.random.key(0))
    pointers = [x.unsafe_buffer_pointer() for x in jax.tree.leaves(state)]
    assert len(set(pointers)) == len(pointers)
