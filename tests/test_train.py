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
        num_updates=4, eval_interval=2)
    tr = make_train(cfg)
    st = tr.init_seeds(jax.vmap(jax.random.PRNGKey)(np.arange(1)))
    ev = lambda s: float(tr.jit_evaluate_seeds(s, jax.vmap(jax.random.PRNGKey)(np.arange(1) + 100))[  # noqa: E731
        "eval/episode_return"][0])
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
        print(f"\n[smoke crawler sppo] eval return: start {start:.2f} -> {[round(x, 2) for x in evals]}; "
              f"train return {[round(x, 2) for x in train]}")
    assert len(set(checks)) == len(checks), "every update changes the parameters"
    late = np.mean(evals[len(evals) // 2:])
    assert late > start + 2.0, (start, evals)
    assert np.nanmean(train[-4:]) > np.nanmean(train[:2]) + 2.0, train


def test_make_train_gives_back_the_trainer_of_an_equal_config():
    """Equal configs (by value) share one Trainer and so its traced programs; another config gets its own, and a
    process keeps the last few (`sppo_jax.train._KEEP_TRAINERS`, an lru_cache keyed on the hashable config)."""
    from sppo_jax import train

    def cfg(**kw):
        return TrainConfig(task="glider-regular", episode_mode="lagged", num_envs=8, unroll_length=16,
                           minibatch_size=32, leader_episodes_per_minibatch=4, follower_samples=2, eval_envs=1,
                           env={"max_control_steps": 8}, **kw)

    a = make_train(cfg(num_updates=2))
    assert make_train(cfg(num_updates=2)) is a  # a distinct but equal config (its env overrides too)
    b = make_train(cfg(num_updates=3))
    assert b is not a and b.config.num_updates == 3 and a.config.num_updates == 2
    others = [make_train(cfg(num_updates=10 + i)) for i in range(train._KEEP_TRAINERS)]
    a2 = make_train(cfg(num_updates=2))
    assert a2 is not a, "the oldest is dropped"
    assert make_train(cfg(num_updates=10 + train._KEEP_TRAINERS - 1)) is others[-1]
    assert make_train.cache_info().currsize == train._KEEP_TRAINERS
    for t in (others[2], others[3], a2):
        assert make_train(t.config) is t


def test_saved_complete_episode_config_loads_as_the_reference_sampler_with_one_episode_per_env():
    cfg = TrainConfig.from_dict({"task": "crawler", "episode_mode": "complete", "num_envs": 16})
    assert cfg.episode_mode == "reference" and cfg.env_share == 1


def test_keys_of_resets_actions_evaluation_and_shuffles_are_all_distinct():
    """Every purpose draws from its own stream (`update_keys`): over several updates, the keys of the training
    resets (and the per-env keys split from them), the rollout's per-step action keys, the planner, the minibatch
    shuffles, the evaluation (its reset and action halves) and the design read-out never coincide, with each other,
    across updates, or with the keys `Trainer.init` used (networks, first env reset). A raw key converts to the
    same typed key."""
    from sppo_jax.train import KEY_PURPOSES, as_key, update_keys

    root = jax.random.key(0)
    np.testing.assert_array_equal(jax.random.key_data(as_key(jax.random.PRNGKey(0))), jax.random.key_data(root))
    k_net, k_env, rng = jax.random.split(root, 3)  # as in Trainer.init
    seen = {"init/net": k_net, "init/env": k_env, "init/rng": rng}
    for u in range(6):
        keys = update_keys(rng, u)
        assert set(keys) == set(KEY_PURPOSES)
        seen.update({f"{u}/{p}": k for p, k in keys.items()})
        for b, k in enumerate(jax.random.split(keys["reset"], 4)):
            seen[f"{u}/reset/env{b}"] = k
        for t in range(8):  # the rollout's step keys and their three parts
            step = jax.random.fold_in(keys["action"], t)
            for i, k in enumerate(jax.random.split(step, 3)):
                seen[f"{u}/action/{t}/{i}"] = k
        for i, k in enumerate(jax.random.split(keys["eval"])):  # evaluation: its resets, its actions
            seen[f"{u}/eval/{i}"] = k
            seen.update({f"{u}/eval/{i}/env{b}": kb for b, kb in enumerate(jax.random.split(k, 4))})
    raw = {name: tuple(np.asarray(jax.random.key_data(k)).tolist()) for name, k in seen.items()}
    by_value = {}
    for name, v in raw.items():
        by_value.setdefault(v, []).append(name)
    clashes = [names for names in by_value.values() if len(names) > 1]
    assert not clashes, clashes[:5]
