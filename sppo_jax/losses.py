"""The loss terms every update shares: the masked mean, the probability ratio, the clipped PPO surrogate and the
squared value loss (docs/algorithm.md, the clipped surrogates and the leader's surrogate), and `tree_where`, the
one pytree select of the package.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

RATIO_LOG_LIMIT = 20.0


def masked_mean(x, mask, axis=None):
    """Mean of ``x`` over the entries where ``mask`` holds (a bool mask, or a numeric one read as ``mask > 0``);
    0 where no entry does. Masked-out entries never reach the sum, so padding that holds inf or NaN leaves the
    mean finite; a NaN in a valid entry makes it NaN, as it should."""
    mask = mask > 0
    return jnp.sum(jnp.where(mask, x, 0.0), axis=axis) / jnp.maximum(jnp.sum(mask, axis=axis), 1)


def tree_where(cond, a, b):
    """``jnp.where(cond, a, b)`` leaf by leaf over two pytrees of one structure; ``cond`` (a scalar, or an array
    over the leading axes of every leaf) is broadcast against each leaf's trailing axes."""
    cond = jnp.asarray(cond)

    def pick(x, y):
        return jnp.where(cond.reshape(cond.shape + (1,) * (jnp.ndim(x) - cond.ndim)), x, y)

    return jax.tree.map(pick, a, b)


def ratio(logp, old_logp, mask):
    """r = exp(logp - old_logp) of valid entries (1 at padding), with a float32 guard: above log r = 20
    (r ~ 4.9e8) r continues linearly in log r, value and slope exp(20) (1 + log r - 20). A design log-prob is a
    sum over up to 29 nodes x 5 dims, so after a few epochs log r can pass 88, where float32 exp overflows to inf
    and the loss, the gradient and then every parameter become NaN (seen in BodyGen crawler runs on a GPU). The
    reference (float64) overflows only at 709; there, as here, the grad-norm clip (40) leaves such a sample's
    gradient dominating the step. Identical to exp below the limit."""
    x = jnp.where(mask > 0, logp - old_logp, 0.0)
    return jnp.exp(jnp.minimum(x, RATIO_LOG_LIMIT)) * (1.0 + jnp.maximum(x - RATIO_LOG_LIMIT, 0.0))


def clipped_surrogate(logp, old_logp, adv, mask, clip: float | None = 0.2):
    """The PPO objective to minimise, -mean_valid min(r A, clip(r, 1 - eps, 1 + eps) A); ``clip=None`` gives
    -mean_valid r A (docs/algorithm.md, the clipped surrogates; BodyGen's joint loss)."""
    r = ratio(logp, old_logp, mask)
    surr = r * adv
    if clip is not None:
        surr = jnp.minimum(surr, jnp.clip(r, 1.0 - clip, 1.0 + clip) * adv)
    return -masked_mean(surr, mask)


def value_loss(value, target, mask):
    """The critics' loss: mean_valid (V - target)^2, targets in normalised return units."""
    return masked_mean((value - target) ** 2, mask)


def ratio_metrics(logp, old_logp, mask, clip):
    """Logged PPO statistics: approx-KL mean(old - new), "kl3" mean(r - 1 - log r), clip fraction."""
    r = ratio(logp, old_logp, mask)
    log_r = jnp.where(mask > 0, logp - old_logp, 0.0)
    out = {"approx_kl": masked_mean(old_logp - logp, mask), "kl3": masked_mean(r - 1.0 - log_r, mask)}
    out["clip_frac"] = (
        masked_mean((jnp.abs(r - 1.0) > clip).astype(r.dtype), mask) if clip is not None else jnp.zeros((), r.dtype)
    )
    return out
