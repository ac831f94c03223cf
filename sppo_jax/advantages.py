"""Advantages and normalisers (docs/algorithm.md, the observation normaliser; advantages and returns).

- GAE over the control steps (gamma 0.995, lambda 0.95): bootstrap from V(final obs) on truncation, not on
  termination; the unroll's last step bootstraps from V(next obs) ("lagged" batches).
- The design return: the undiscounted sum of the episode's (shifted) control rewards (BodyGen's temporal credit
  assignment), minus the design critic.
- `RunningNorm`: the reference's running mean/var (exact parallel merge, population variance), used for the
  shared observation normaliser (clip +-10) and, scale only, for the design and control returns.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
from flax import struct


@struct.dataclass
class RunningNorm:
    """count n, mean [d], var [d] (population). Identity until the first update."""

    count: jax.Array
    mean: jax.Array
    var: jax.Array

    @classmethod
    def create(cls, dim: int, dtype=jnp.float32) -> "RunningNorm":
        return cls(count=jnp.zeros((), dtype), mean=jnp.zeros((dim,), dtype), var=jnp.zeros((dim,), dtype))

    def update(self, x: jax.Array, mask: jax.Array) -> "RunningNorm":
        """Merge the rows ``x`` [M, d] where ``mask`` [M] into the statistics (weight n_old / (n_old + m)); the
        other rows never reach a sum, whatever they hold."""
        on = mask[:, None]
        m = jnp.sum(mask.astype(x.dtype))
        safe_m = jnp.maximum(m, 1.0)
        mean_x = jnp.sum(jnp.where(on, x, 0.0), axis=0) / safe_m
        var_x = jnp.sum(jnp.where(on, (x - mean_x) ** 2, 0.0), axis=0) / safe_m
        total = self.count + m
        a = self.count / jnp.maximum(total, 1.0)
        var = a * self.var + (1 - a) * var_x + a * (1 - a) * (mean_x - self.mean) ** 2
        mean = a * self.mean + (1 - a) * mean_x
        keep = m == 0
        return RunningNorm(count=total, mean=jnp.where(keep, self.mean, mean), var=jnp.where(keep, self.var, var))

    @property
    def std(self) -> jax.Array:
        return jnp.sqrt(self.var)

    def normalize(self, x: jax.Array, clip: float | None = None, demean: bool = True) -> jax.Array:
        """(x - mean) / (std + 1e-8), clipped to +-clip; the identity while count == 0."""
        y = x
        if demean:
            y = y - self.mean
        y = y / (self.std + 1e-8)
        if clip is not None:
            y = jnp.clip(y, -clip, clip)
        return jnp.where(self.count > 0, y, x)

    def scale(self) -> jax.Array:
        """std + 1e-8 (the return normalisers divide by it; docs/algorithm.md, advantages and returns multiplies values
        by it)."""
        return jnp.where(self.count > 0, self.std + 1e-8, 1.0)


def gae(reward, value, next_value, terminated, done, valid, gamma: float, lam: float):
    """Generalised advantage estimation over a time-major [T, B] batch (docs/algorithm.md, advantages and returns).

    delta_t = r_t + gamma * next_value_t * (1 - terminated_t) - V_t;  A_t = delta_t + gamma*lam*A_{t+1}*(1 - done_t).
    ``next_value`` is V(s_{t+1}) of the same episode (the caller passes V(final obs) at truncations and the
    bootstrap value after the last step). Steps with ``valid`` False (design steps, idle steps) get A = 0 and
    cut the recursion like a done. Returns advantages [T, B].
    """
    not_term = 1.0 - terminated.astype(reward.dtype)
    delta = reward + gamma * next_value * not_term - value
    cont = (1.0 - done.astype(reward.dtype)) * valid.astype(reward.dtype)

    def body(carry, x):
        d, c, v = x
        a = jnp.where(v, d + gamma * lam * c * carry, 0.0)
        return a, a

    _, adv = jax.lax.scan(body, jnp.zeros_like(reward[0]), (delta, cont, valid), reverse=True)
    return adv


def standardize(x, mask):
    """(x - mean) / std over the masked entries, unbiased std, no epsilon (docs/algorithm.md, advantages and returns;
    guarded for n < 2)."""
    n = jnp.sum(mask.astype(x.dtype))
    mean = jnp.sum(jnp.where(mask, x, 0.0)) / jnp.maximum(n, 1.0)
    var = jnp.sum(jnp.where(mask, (x - mean) ** 2, 0.0)) / jnp.maximum(n - 1.0, 1.0)
    std = jnp.sqrt(var)
    return jnp.where(mask, (x - mean) / jnp.where(std > 0, std, 1.0), 0.0)
