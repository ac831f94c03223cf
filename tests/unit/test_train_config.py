"""The trainer without training: one Trainer per equal config, old saved configs, one PRNG key stream per
purpose."""

import jax
import numpy as np
import pytest

from sppo_jax.config import TrainConfig
from sppo_jax.train import make_train

pytestmark = pytest.mark.xdist_group("cli")  # the smoke preset's programs, compiled once per worker


def test_make_train_gives_back_the_trainer_of_an_equal_config(tiny_config):
    """Equal configs (by value) share one Trainer and so its traced programs; another config gets its own, and a
    process keeps the last few (`sppo_jax.train._KEEP_TRAINERS`, an lru_cache keyed on the hashable config)."""
    from sppo_jax import train

    cfg = tiny_config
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
