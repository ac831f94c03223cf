"""Data-parallel training over the devices of one host (or, after `jax.distributed.initialize`, several hosts)
with `jax.sharding`: the env batch of the rollout carry is split over a 1-D mesh axis ``"data"``; parameters,
optimiser states, normalisers and the rng are replicated.

The update itself is unchanged: it is the same jitted program, partitioned by XLA (GSPMD). Every batch
reduction in it -- the normaliser statistics, advantage standardisation, the minibatch gathers, the loss means
and hence the gradients -- is a reduction over the *global* batch, so the sharded run computes what the
single-device run with the same total batch computes (up to floating-point summation order). Checkpoints hold
host arrays, so a run resumes on any device count that divides ``num_envs``.
"""

from __future__ import annotations

import jax
import numpy as np
from jax.sharding import Mesh, NamedSharding
from jax.sharding import PartitionSpec as P

from sppo_jax.config import ConfigError

AXIS = "data"


def make_mesh(num_devices: int | None = None) -> Mesh:
    """A 1-D mesh over the first ``num_devices`` devices (default: all devices jax sees)."""
    devices = jax.devices()
    n = len(devices) if not num_devices else int(num_devices)
    if n < 1 or n > len(devices):
        raise ConfigError(f"--devices {n}: jax sees {len(devices)} device(s)")
    return Mesh(np.asarray(devices[:n]), (AXIS,))


def state_shardings(state, num_envs: int, mesh: Mesh, seed_axis: bool = True):
    """A sharding per leaf of a (seed-stacked if ``seed_axis``) TrainState: leaves of the rollout carry whose
    env axis has ``num_envs`` entries are split along it, everything else is replicated."""
    n = mesh.devices.size
    if num_envs % n:
        raise ConfigError(f"num_envs ({num_envs}) must be divisible by the number of devices ({n})")
    env_axis = 1 if seed_axis else 0
    replicated = NamedSharding(mesh, P())

    def spec(x):
        if x.ndim > env_axis and x.shape[env_axis] == num_envs:
            return NamedSharding(mesh, P(*([None] * env_axis + [AXIS])))
        return replicated

    carry = jax.tree.map(spec, state.carry)
    rest = jax.tree.map(lambda _: replicated, state.replace(carry=None))
    return rest.replace(carry=carry)


def shard_state(state, num_envs: int, mesh: Mesh, seed_axis: bool = True):
    """Place ``state`` on the mesh (env batch split, the rest replicated)."""
    return jax.device_put(state, state_shardings(state, num_envs, mesh, seed_axis))


def sharded_train_chunk(trainer, state, mesh: Mesh, seed_axis: bool = True):
    """The jitted (seed-vmapped if ``seed_axis``) training chunk with the state kept in its sharding across
    calls (no resharding, no recompiles between chunks; the state buffers are donated)."""
    sh = state_shardings(state, trainer.config.num_envs, mesh, seed_axis)
    fn = trainer.train_chunk_seeds if seed_axis else trainer.train_chunk
    return jax.jit(fn, in_shardings=(sh,), out_shardings=(sh, NamedSharding(mesh, P())), donate_argnums=0)
