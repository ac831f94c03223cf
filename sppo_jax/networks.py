"""BodyGen's MoSAT policy and critic: six separate TransformerSimple sub-networks (docs/algorithm.md, networks).

Leader θ_L = {"skeleton", "attribute"} policies, follower θ_F = {"control"} policy, critic = one sub-network per
stage. No parameters are shared between any two of them (docs/algorithm.md, networks), so leader log-probs depend on θ_L
only and follower log-probs on θ_F only. Everything works on batches with any leading shape: nodes [..., N, D],
node_mask [..., N], body_index [..., N]; padded nodes (node_mask False) may hold anything, they never change a real
node's output.

``compute_dtype`` bfloat16 (docs/algorithm.md, networks) runs each transformer's matmul inputs and activations in
bf16 with float32 accumulation; the residual stream, LayerNorm statistics, softmax, the heads, the critic's MLP and
the log-probs stay float32, as do the parameters (master weights). None (float32) is the plain float path. At the
crawler's shapes bf16 moves a state's attribute log-prob (sigma = exp(-2.3)) by 0.008 on average (max 0.041) at
initialisation, ten times that with 10x larger mean heads; the control log-prob by 0.0005 (max 0.003).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import Any

import flax.linen as nn
import jax
import jax.numpy as jnp
import numpy as np

from envs_mjx.types import ATTRIBUTE, CONTROL, SKELETON, Action, Observation, ObsSpec
from sppo_jax.compact import identity, tile_layout, token_layout
from sppo_jax.fused import TILE_ROWS, fused_block, fused_block_tangent

STAGES = (SKELETON, ATTRIBUTE, CONTROL)
STAGE_NAMES = ("skeleton", "attribute", "control")  # keys of the parameter pytrees, by stage id
HIDDEN, NUM_BLOCKS, FFN_DIM, MAX_INDEX = 64, 3, 256, 256  # docs/algorithm.md, networks
NUM_SKELETON_OPS = 3  # no-op, add child, remove (docs/algorithm.md, the episode)
ATTRIBUTE_LOG_STD_INIT = -2.3  # docs/algorithm.md, networks
CRITIC_HIDDEN = (512, 256)  # docs/algorithm.md, networks
_HALF_LOG_2PI = 0.5 * math.log(2.0 * math.pi)


def _uniform(bound: float):
    return lambda key, shape, dtype: jax.random.uniform(key, shape, dtype, -bound, bound)


class Linear(nn.Module):
    """torch.nn.Linear with PyTorch's default init: weight and bias ~ U(±1/√fan_in) (docs/algorithm.md, networks).

    ``head=True`` is the rescaled output head (docs/algorithm.md, networks): the default weight ×0.1 and a zero bias.
    ``dtype`` (None: the parameters' dtype) is the dtype of the matmul's inputs, accumulated and returned in float32.
    """

    features: int
    head: bool = False
    param_dtype: Any = jnp.float32
    dtype: Any = None

    @nn.compact
    def __call__(self, x):
        fan_in = x.shape[-1]
        bound = 1.0 / math.sqrt(fan_in)
        w = self.param(
            "kernel", _uniform(bound * (0.1 if self.head else 1.0)), (fan_in, self.features), self.param_dtype
        )
        b = self.param(
            "bias", nn.initializers.zeros if self.head else _uniform(bound), (self.features,), self.param_dtype
        )
        if self.dtype is None:
            return x @ w + b
        return jnp.matmul(x.astype(self.dtype), w.astype(self.dtype), preferred_element_type=jnp.float32) + b


def _cast(dtype):
    """x ↦ x in the compute dtype (identity for None): where an activation is stored for the next matmul."""
    return (lambda x: x) if dtype is None else (lambda x: x.astype(dtype))


def _accumulating(dtype):
    """The dots' accumulation dtype for a compute dtype: float32 for bf16 inputs, None (the inputs') otherwise."""
    return None if dtype is None else jnp.float32


@jax.custom_jvp
def index_embed(table, index):
    """``table[index]``: rows of an embedding table [R, F] for integer indices [...] in [0, R), as [..., F].

    The primal is the gather. Its tangent is written as ``one_hot(index) @ t_table``, so reverse mode (the
    transpose) is a matmul with the one-hot instead of a scatter-add into the table, and forward mode (the
    Fisher-vector products' JVPs, docs/algorithm.md, the leader's CG solve) stays a plain linear map."""
    return jnp.take(table, index, axis=0)


@index_embed.defjvp
def _index_embed_jvp(primals, tangents):
    table, index = primals
    t_table = tangents[0]
    return index_embed(table, index), jax.nn.one_hot(index, table.shape[0], dtype=t_table.dtype) @ t_table


@functools.partial(jax.custom_jvp, nondiff_argnums=(3,))
def layer_norm(x, scale, bias, epsilon: float):
    """LayerNorm over the last axis, as `flax.linen.LayerNorm(use_fast_variance=False)` computes it:
    (x - mean) * (rsqrt(var + epsilon) * scale) + bias with var = mean((x - mean)^2).

    Its tangent is written in closed form, x_hat' = r (x' - mean(x') - x_hat mean(x_hat x')) with x_hat the
    normalised input and r = rsqrt(var + epsilon), so reverse mode (its transpose) and forward mode (the
    Fisher-vector products) keep only x_hat and r per row, not the chain of centred, squared and averaged
    intermediates that differentiating the primal formula stores."""
    mean = jnp.mean(x, axis=-1, keepdims=True)
    var = jnp.mean(jnp.square(x - mean), axis=-1, keepdims=True)
    return (x - mean) * (jax.lax.rsqrt(var + epsilon) * scale) + bias


@layer_norm.defjvp
def _layer_norm_jvp(epsilon, primals, tangents):
    x, scale, bias = primals
    t_x, t_scale, t_bias = tangents
    mean = jnp.mean(x, axis=-1, keepdims=True)
    r = jax.lax.rsqrt(jnp.mean(jnp.square(x - mean), axis=-1, keepdims=True) + epsilon)
    x_hat = (x - mean) * r
    t_hat = r * (t_x - jnp.mean(t_x, axis=-1, keepdims=True) - x_hat * jnp.mean(x_hat * t_x, axis=-1, keepdims=True))
    return layer_norm(x, scale, bias, epsilon), t_hat * scale + x_hat * t_scale + t_bias


@jax.custom_jvp
def silu(x):
    """x * sigmoid(x), as `flax.linen.silu`. Its tangent is one product, t * s (1 + x (1 - s)) with s = sigmoid(x),
    instead of the product rule's two terms, so its transpose is one elementwise pass over the FFN's hidden layer."""
    return x * jax.nn.sigmoid(x)


@silu.defjvp
def _silu_jvp(primals, tangents):
    (x,), (t,) = primals, tangents
    s = jax.nn.sigmoid(x)
    return x * s, t * (s * (1 + x * (1 - s)))


class LayerNorm(nn.Module):
    """`layer_norm` with affine parameters ``scale`` (ones) and ``bias`` (zeros) over the last axis: the parameters
    and outputs of `flax.linen.LayerNorm(epsilon, use_fast_variance=False)`, with the cheaper derivatives."""

    epsilon: float = 1e-5
    param_dtype: Any = jnp.float32

    @nn.compact
    def __call__(self, x):
        scale = self.param("scale", nn.initializers.ones, (x.shape[-1],), self.param_dtype)
        bias = self.param("bias", nn.initializers.zeros, (x.shape[-1],), self.param_dtype)
        return layer_norm(x, scale, bias, self.epsilon)


class Block(nn.Module):
    """Pre-LN block (docs/algorithm.md, networks): h += Attn(LN1(h)); h += FFN(LN2(h)).

    Attn: one head of width 64, q/k/v Linear(64→64), softmax(q·kᵀ/√64) over real keys only, output = weights·v,
    no output projection. FFN: Linear(64→256) → SiLU → Linear(256→64). LayerNorm eps 1e-5, affine.

    With a compute ``dtype`` (bf16) the LayerNorm outputs, q/k/v, the attention weights and the FFN's hidden layer
    are stored in it; h, the LayerNorm statistics, the scores and the softmax stay float32.

    ``pack``/``unpack`` (`compact.token_layout`): h is the packed list of real nodes [C, 64] and attention runs on
    the padded [..., N] layout in between; with the identities h is [..., N, 64]. With ``segments`` (`compact.
    tile_layout`'s [tiles, R] state numbers) h is tiles [tiles, R, 64] and attention runs within each tile, a row
    seeing the rows of its own state only, with no unpacking. With ``root`` (the layout's map to the roots' rows)
    the block returns the root's output alone, [..., 64]: every node's keys and values (unpacked to the padded
    layout), but the root's query, attention, LN2 and FFN only (a critic reads its last block at the root alone).

    ``fused``: once the parameters exist, the block as fused kernels with the same parameters (`sppo_jax.fused`,
    float32) on the tiles that ``segments`` number (`compact.tile_layout`; None: the padded layout, a tile per
    state): "reverse" differentiable in reverse mode only (`fused_block`), "forward" in forward mode only
    (`fused_block_tangent`); None: XLA's, for which a tile layout's pack/unpack serve as any other. ``fused_rows``:
    the kernels' tile rows at least (smaller tiles joined, `fused.TILE_ROWS`).
    """

    param_dtype: Any = jnp.float32
    dtype: Any = None
    fused: str | None = None
    fused_rows: int = TILE_ROWS  # the fused kernels' tile rows at least (`sppo_jax.fused.TILE_ROWS`)

    @nn.compact
    def __call__(self, h, node_mask, pack, unpack, root=None, segments=None):
        if self.fused is not None and not self.is_initializing():
            kernels = {"reverse": fused_block, "forward": fused_block_tangent}[self.fused]
            seg = node_mask if segments is None else segments
            out = kernels(h, seg, self.variables["params"], None, self.fused_rows)
            return out if root is None else root(out)
        dense = functools.partial(Linear, param_dtype=self.param_dtype, dtype=self.dtype)
        norm = functools.partial(LayerNorm, epsilon=1e-5, param_dtype=self.param_dtype)
        cast, acc = _cast(self.dtype), _accumulating(self.dtype)
        in_tiles = segments is not None and root is None  # attention within the tiles, no unpacking
        to_keys = identity if in_tiles else unpack
        y = cast(norm(name="ln1")(h))
        if root is None:
            q = to_keys(cast(dense(HIDDEN, name="query")(y)))
        else:
            q = cast(dense(HIDDEN, name="query")(root(y)))[..., None, :]
        k, v = (to_keys(cast(dense(HIDDEN, name=n)(y))) for n in ("key", "value"))
        scores = jnp.einsum("...qd,...kd->...qk", q, k, preferred_element_type=acc) / math.sqrt(HIDDEN)
        # Key mask with a finite floor: padded keys (in tiles: other states' rows and empty ones) get weight
        # exactly 0, and a row with no key (an empty tile row; never a real graph's, whose root is real) stays
        # finite instead of becoming NaN.
        sees = same_state(segments) if in_tiles else node_mask[..., None, :]
        scores = jnp.where(sees, scores, jnp.finfo(scores.dtype).min)
        weights = cast(jax.nn.softmax(scores, axis=-1))
        attn = jnp.einsum("...qk,...kd->...qd", weights, v, preferred_element_type=acc)
        if root is not None:
            h = root(h) + attn[..., 0, :]
        else:
            h = h + (attn if in_tiles else pack(attn))
        y = cast(norm(name="ln2")(h))
        return h + dense(HIDDEN, name="ffn_out")(cast(silu(dense(FFN_DIM, name="ffn_in")(y))))


def same_state(segments: jax.Array) -> jax.Array:
    """Which rows of a tile each row attends to, from `compact.tile_layout`'s ``segments`` [..., R] (1 + the
    state's index; 0: an empty row): the rows of its own state. bool [..., R, R]."""
    return (segments[..., :, None] == segments[..., None, :]) & (segments[..., None, :] > 0)


class TransformerSimple(nn.Module):
    """BodyGen's TransformerSimple (docs/algorithm.md, networks): per-node Linear(in→64) + Embedding(256,
    64)[body_index], 3 pre-LN blocks, no final LayerNorm. Returns [..., N, 64]; rows of padded nodes are meaningless
    (computed, or zero when packed). ``dtype``: the compute dtype of the projection and the blocks (None: the
    parameters'). ``tokens``: the per-node layers run on the batch's real nodes packed at that many rows per state
    (`compact.token_layout`; NaN outputs if they do not fit); None: on every slot. ``root_only``: return the root's
    row alone, [..., 64], with the last block computed at the root alone (`Block`; the critics' use); the same
    parameters and the same root output. ``tiles``: with ``tokens``, the real nodes in tiles of several states
    (`compact.tile_layout`) instead of one list (`compact.token_layout`), so attention runs within the tiles and
    no block unpacks to the padded layout. ``fused``: the blocks as fused kernels (`Block`'s modes), with
    ``tokens`` on the real nodes in tiles (whatever ``tiles`` says), else on the padded layout, in kernel tiles of
    ``fused_rows`` rows at least."""

    param_dtype: Any = jnp.float32
    dtype: Any = None
    tokens: int | None = None
    root_only: bool = False
    fused: str | None = None
    fused_rows: int = TILE_ROWS
    tiles: bool = False

    @nn.compact
    def __call__(self, x, node_mask, body_index):
        x = jnp.where(node_mask[..., None], x, 0)  # padded rows are content-free: garbage (even NaN) cannot leak
        body_index = jnp.where(node_mask, body_index, 0)
        segments = None
        in_tiles = self.fused is not None or self.tiles
        if in_tiles and self.tokens is not None and self.tokens < node_mask.shape[-1]:
            pack, unpack, overflow, root, segments = tile_layout(node_mask, self.tokens)
        else:
            pack, unpack, overflow, root = token_layout(node_mask, self.tokens)
        x, body_index = pack(x), pack(body_index[..., None])[..., 0]
        h = Linear(HIDDEN, param_dtype=self.param_dtype, dtype=self.dtype, name="input_proj")(x)
        table = nn.Embed(  # the parameter only (index_embed/embedding [256, 64]); the lookup is `index_embed`
            MAX_INDEX,
            HIDDEN,
            embedding_init=nn.initializers.normal(1.0),
            param_dtype=self.param_dtype,
            name="index_embed",
        ).embedding
        h = h + index_embed(table, body_index)
        for i in range(NUM_BLOCKS):
            last = self.root_only and i == NUM_BLOCKS - 1
            h = Block(self.param_dtype, self.dtype, self.fused, self.fused_rows, name=f"block_{i}")(
                h, node_mask, pack, unpack, root if last else None, segments
            )
        h = h if self.root_only else unpack(h)
        return h if overflow is None else jnp.where(overflow, jnp.nan, h)


class Policy(nn.Module):
    """One stage's policy (docs/algorithm.md, networks): TransformerSimple on the node-row ``columns`` (None = full row)
    + a per-node Linear head; with ``log_std_shape`` it also returns a learnable state-independent log-std. The
    transformer runs in the compute ``dtype``, the head in the parameters'."""

    columns: tuple | None
    features: int
    head_name: str
    mean_head: bool = False  # True: ×0.1 weight, zero bias (the Gaussian mean heads)
    log_std_shape: tuple | None = None
    log_std_init: float = 0.0
    param_dtype: Any = jnp.float32
    dtype: Any = None
    tokens: int | None = None  # TransformerSimple.tokens
    fused: str | None = None  # TransformerSimple.fused
    fused_rows: int = TILE_ROWS  # TransformerSimple.fused_rows
    tiles: bool = False  # TransformerSimple.tiles

    @nn.compact
    def __call__(self, nodes, node_mask, body_index):
        x = nodes if self.columns is None else nodes[..., np.asarray(self.columns)]
        trunk = TransformerSimple(
            self.param_dtype,
            self.dtype,
            self.tokens,
            fused=self.fused,
            fused_rows=self.fused_rows,
            tiles=self.tiles,
            name="transformer",
        )
        h = trunk(x, node_mask, body_index)
        out = Linear(self.features, head=self.mean_head, param_dtype=self.param_dtype, name=self.head_name)(h)
        if self.log_std_shape is None:
            return out
        return out, self.param(
            "action_log_std", nn.initializers.constant(self.log_std_init), self.log_std_shape, self.param_dtype
        )


class Critic(nn.Module):
    """One stage's critic (docs/algorithm.md, networks): TransformerSimple(full row) → Linear(64→512) → tanh →
    Linear(512→256) → tanh → Linear(256→1) (×0.1 head). The state value is the output at node 0, the root; returns
    [...]. The transformer runs in the compute ``dtype``, the MLP in the parameters'."""

    param_dtype: Any = jnp.float32
    dtype: Any = None
    tokens: int | None = None  # TransformerSimple.tokens
    fused: str | None = None  # TransformerSimple.fused
    fused_rows: int = TILE_ROWS  # TransformerSimple.fused_rows
    tiles: bool = False  # TransformerSimple.tiles

    @nn.compact
    def __call__(self, nodes, node_mask, body_index):
        # the value is read at the root alone, so the last block runs there alone (TransformerSimple.root_only)
        trunk = TransformerSimple(
            self.param_dtype,
            self.dtype,
            self.tokens,
            root_only=True,
            fused=self.fused,
            fused_rows=self.fused_rows,
            tiles=self.tiles,
            name="transformer",
        )
        h = trunk(nodes, node_mask, body_index)
        for i, width in enumerate(CRITIC_HIDDEN):
            h = jnp.tanh(Linear(width, param_dtype=self.param_dtype, name=f"mlp_{i}")(h))
        return Linear(1, head=True, param_dtype=self.param_dtype, name="value_head")(h)[..., 0]


@dataclasses.dataclass(frozen=True)
class Networks:
    """The flax modules (static, hashable: close over it or pass it as a static jit argument)."""

    obs_spec: ObsSpec
    skeleton: Policy
    attribute: Policy
    control: Policy
    critic: Critic  # one architecture, three parameter sets (critic_params[stage name])
    dtype: Any  # the parameters' (and log-probs') dtype
    compute_dtype: Any = None  # the transformers' matmul-input dtype; None: dtype

    def with_tokens(self, tokens: int | None, tiles: bool = False) -> "Networks":
        """The same networks (same parameters) with the per-node layers packed at ``tokens`` real nodes per state,
        in one list (`compact.token_layout`) or with ``tiles`` (and for fused blocks) in tiles of several states
        (`compact.tile_layout`); None: every slot."""
        modules = {f: getattr(self, f).clone(tokens=tokens, tiles=tiles) for f in _MODULES}
        return dataclasses.replace(self, **modules)

    def fused(self, mode: str = "reverse", rows: int = TILE_ROWS) -> "Networks":
        """The same networks (same parameters, same tokens per state) with their transformer blocks as fused kernels
        (`sppo_jax.fused`) in kernel tiles of ``rows`` rows at least, differentiable in reverse mode alone
        ("reverse") or in forward mode alone ("forward")."""
        modules = {f: getattr(self, f).clone(fused=mode, fused_rows=rows) for f in _MODULES}
        return dataclasses.replace(self, **modules)


_MODULES = ("skeleton", "attribute", "control", "critic")  # the Networks fields that are flax modules


COMPUTE_DTYPES = ("float32", "bfloat16")


def _compute_dtype(compute_dtype: str, param_dtype) -> Any:
    """The modules' compute dtype for the config's name: None (the parameters' dtype) for "float32", bfloat16 for
    "bfloat16", which needs float32 parameters (its accumulation dtype; a float64 run is the exact reference)."""
    if compute_dtype not in COMPUTE_DTYPES:
        raise ValueError(f"unknown compute_dtype {compute_dtype!r}; valid: {', '.join(COMPUTE_DTYPES)}")
    if compute_dtype == "float32":
        return None
    if param_dtype != jnp.float32:
        raise ValueError(f"compute_dtype 'bfloat16' needs float32 parameters, not {param_dtype} (jax_enable_x64 off)")
    return jnp.dtype(jnp.bfloat16)


def make_networks(
    obs_spec: ObsSpec, control_log_std_init: float, param_dtype: Any = None, compute_dtype: str = "float32"
) -> Networks:
    """Build the six sub-networks (docs/algorithm.md, networks). ``control_log_std_init`` is task dependent (0.0 or
    -0.5, docs/algorithm.md, networks); ``param_dtype`` defaults to float32, or float64 when jax_enable_x64 is on (the
    reference runs in float64). ``compute_dtype`` "bfloat16" runs the transformers in bf16 with float32 accumulation
    (module docstring; float32 parameters only, so an error under jax_enable_x64), "float32" in the parameters'
    dtype."""
    dtype = jnp.dtype(jax.dtypes.canonicalize_dtype(jnp.float64) if param_dtype is None else param_dtype)
    compute = _compute_dtype(compute_dtype, dtype)
    design = tuple(obs_spec.design_columns)
    common = dict(param_dtype=dtype, dtype=compute)
    return Networks(
        obs_spec=obs_spec,
        skeleton=Policy(design, NUM_SKELETON_OPS, "action_logits", **common),
        attribute=Policy(
            design,
            obs_spec.design_dim,
            "action_mean",
            mean_head=True,
            log_std_shape=(obs_spec.design_dim,),
            log_std_init=ATTRIBUTE_LOG_STD_INIT,
            **common,
        ),
        control=Policy(
            None,
            1,
            "action_mean",
            mean_head=True,
            log_std_shape=(),
            log_std_init=float(control_log_std_init),
            **common,
        ),
        critic=Critic(**common),
        dtype=dtype,
        compute_dtype=compute,
    )


def init_params(networks: Networks, key: jax.Array) -> tuple[dict, dict, dict]:
    """(leader_params {"skeleton", "attribute"}, follower_params {"control"}, critic_params {"skeleton",
    "attribute", "control"}) at the PyTorch-default initialisation (docs/algorithm.md, networks). Jittable, but XLA
    inlines one threefry per parameter tensor, so a jitted init compiles slowly on CPU (~30 s on a busy 2-core box)."""
    n, d = networks.obs_spec.num_nodes, networks.obs_spec.feature_dim
    dummy = (jnp.zeros((1, n, d), networks.dtype), jnp.ones((1, n), bool), jnp.zeros((1, n), jnp.int32))
    keys = jax.random.split(key, 6)
    init = lambda module, k: module.init(k, *dummy)["params"]
    leader = {"skeleton": init(networks.skeleton, keys[0]), "attribute": init(networks.attribute, keys[1])}
    follower = {"control": init(networks.control, keys[2])}
    critics = jax.vmap(lambda k: init(networks.critic, k))(keys[3:])  # same architecture: one traced init
    critic = {name: jax.tree.map(lambda x: x[i], critics) for i, name in enumerate(STAGE_NAMES)}
    return leader, follower, critic


# ---- policy heads (docs/algorithm.md, networks) ----------------------------------------------------------------------


def skeleton_logits(networks: Networks, leader_params, nodes, node_mask, body_index) -> jax.Array:
    """Per-node logits over {no-op, add, remove}: [..., N, 3]."""
    return networks.skeleton.apply({"params": leader_params["skeleton"]}, nodes, node_mask, body_index)


def attribute_dist(networks: Networks, leader_params, nodes, node_mask, body_index):
    """(mean [..., N, 5], log_std [5]) of the per-node diagonal Gaussian over design deltas (no tanh)."""
    return networks.attribute.apply({"params": leader_params["attribute"]}, nodes, node_mask, body_index)


def control_dist(networks: Networks, follower_params, nodes, node_mask, body_index):
    """(mean [..., N], log_std []) of the per-node Gaussian control action."""
    mean, log_std = networks.control.apply({"params": follower_params["control"]}, nodes, node_mask, body_index)
    return mean[..., 0], log_std


# ---- per-state log-probabilities and entropies: sums over real nodes (docs/algorithm.md, networks) -------------------


def skeleton_log_prob(logits, ops, node_mask) -> jax.Array:
    """Σ_{real nodes} log Cat(ops | logits): [...]. Ops of padded nodes are ignored."""
    ops = jnp.where(node_mask, ops, 0).astype(jnp.int32)
    logp = jnp.take_along_axis(jax.nn.log_softmax(logits), ops[..., None], axis=-1)[..., 0]
    return jnp.where(node_mask, logp, 0).sum(-1)


def gaussian_log_prob(mean, log_std, x, node_mask) -> jax.Array:
    """Σ_{real nodes} Σ_{dims} log N(x | mean, exp(log_std)²): [...]. mean/x are [..., N] or [..., N, A]; log_std
    broadcasts against them. Root node included (docs/algorithm.md, the episode: the root's control is sampled and
    scored, then ignored)."""
    real = node_mask.reshape(node_mask.shape + (1,) * (jnp.ndim(mean) - node_mask.ndim))
    x = jnp.where(real, x, 0)  # garbage at padded nodes never reaches the gradient
    logp = -0.5 * jnp.square((x - mean) * jnp.exp(-log_std)) - log_std - _HALF_LOG_2PI
    logp = logp.reshape(node_mask.shape + (-1,)).sum(-1)
    return jnp.where(node_mask, logp, 0).sum(-1)


def skeleton_entropy(logits, node_mask) -> jax.Array:
    """Σ_{real nodes} entropy of the per-node categorical: [...] (logging only; no entropy term in the loss)."""
    logp = jax.nn.log_softmax(logits)
    return jnp.where(node_mask, -(jnp.exp(logp) * logp).sum(-1), 0).sum(-1)


def gaussian_entropy(log_std, node_mask) -> jax.Array:
    """Σ_{real nodes} Σ_{dims} (½ log 2πe + log σ): [...] (logging only)."""
    return node_mask.sum(-1) * jnp.sum(log_std + _HALF_LOG_2PI + 0.5)


# ---- whole-policy functions on Observation / Action batches ----------------------------------------------------


def _stage_params(stage_id: int, leader_params, follower_params):
    return follower_params if stage_id == CONTROL else leader_params


def stage_log_prob(networks: Networks, params, stage_id: int, obs: Observation, action: Action) -> jax.Array:
    """log π(a|s) [...] of stage ``stage_id`` (static) for a stage-sorted batch; ``params`` = leader_params for
    stages 0/1, follower_params for stage 2. Runs only that stage's sub-network."""
    graph = (obs.nodes, obs.node_mask, obs.body_index)
    if stage_id == SKELETON:
        return skeleton_log_prob(skeleton_logits(networks, params, *graph), action.skeleton, obs.node_mask)
    if stage_id == ATTRIBUTE:
        return gaussian_log_prob(*attribute_dist(networks, params, *graph), action.attributes, obs.node_mask)
    return gaussian_log_prob(*control_dist(networks, params, *graph), action.control, obs.node_mask)


def log_prob(
    networks: Networks, leader_params, follower_params, obs: Observation, action: Action, stages: tuple = STAGES
) -> jax.Array:
    """log π(a|s) [...] of each state's own stage for a mixed-stage batch: runs the sub-network of every stage in
    the static ``stages`` on the whole batch and selects by obs.stage (states of other stages get 0)."""
    out = jnp.zeros(obs.stage.shape, networks.dtype)
    for s in stages:
        lp = stage_log_prob(networks, _stage_params(s, leader_params, follower_params), s, obs, action)
        out = jnp.where(obs.stage == s, lp, out)
    return out


def sample_actions(
    networks: Networks,
    leader_params,
    follower_params,
    obs: Observation,
    key: jax.Array,
    deterministic: bool | tuple = False,
    stages: tuple = STAGES,
) -> tuple[Action, jax.Array]:
    """(Action, log π(a|s) [...]) for a batch of observations of possibly mixed stages (docs/algorithm.md, the episode;
    networks).

    Each state gets its own stage's part of the Action; the other parts and padded nodes are 0 (as in the
    reference). Every stage in the static ``stages`` runs on the whole batch and is selected by obs.stage: in a
    vmapped rollout any env may be in any stage, so the default pays three policy passes per state. A caller that
    knows all states are control states passes ``stages=(CONTROL,)`` (leader_params may then be None); states of
    an omitted stage get a zero action and log-prob 0. The key is split per stage id, so the sample of a state does
    not depend on ``stages``. ``deterministic`` (docs/algorithm.md, evaluation): argmax ops, mean
    attributes, mean control; a tuple of stage ids makes only those stages deterministic (e.g. ``(CONTROL,)``: sampled
    designs, mean controls), and the sampled stages draw what they would draw with ``deterministic=False``.
    """
    graph, mask = (obs.nodes, obs.node_mask, obs.body_index), obs.node_mask
    keys = jax.random.split(key, len(STAGES))
    parts = {
        "skeleton": jnp.zeros(mask.shape, jnp.int32),
        "attributes": jnp.zeros(mask.shape + (networks.obs_spec.design_dim,), networks.dtype),
        "control": jnp.zeros(mask.shape, networks.dtype),
    }
    logp = jnp.zeros(obs.stage.shape, networks.dtype)
    for s in stages:
        params = _stage_params(s, leader_params, follower_params)
        det = s in deterministic if isinstance(deterministic, tuple) else bool(deterministic)
        if s == SKELETON:
            logits = skeleton_logits(networks, params, *graph)
            a = jnp.argmax(logits, -1) if det else jax.random.categorical(keys[s], logits)
            a = a.astype(jnp.int32)
            lp, field = skeleton_log_prob(logits, a, mask), "skeleton"
        else:
            mean, log_std = (attribute_dist if s == ATTRIBUTE else control_dist)(networks, params, *graph)
            a = mean if det else mean + jnp.exp(log_std) * jax.random.normal(keys[s], mean.shape, mean.dtype)
            lp, field = gaussian_log_prob(mean, log_std, a, mask), ("attributes" if s == ATTRIBUTE else "control")
        on = (obs.stage[..., None] == s) & mask
        parts[field] = jnp.where(on.reshape(on.shape + (1,) * (a.ndim - on.ndim)), a, 0)
        logp = jnp.where(obs.stage == s, lp, logp)
    return Action(**parts), logp


# ---- critic (docs/algorithm.md, networks) ----------------------------------------------------------------------------


def stage_value(networks: Networks, critic_params, stage_id: int, nodes, node_mask, body_index) -> jax.Array:
    """V(s) [...] from the critic of stage ``stage_id`` (static), for stage-sorted batches (normalised units,
    docs/algorithm.md, advantages and returns)."""
    return networks.critic.apply({"params": critic_params[STAGE_NAMES[stage_id]]}, nodes, node_mask, body_index)


def value(networks: Networks, critic_params, stage, nodes, node_mask, body_index, stages: tuple = STAGES):
    """V(s) [...] from each state's own stage critic: the critics of the static ``stages`` run on the whole batch
    and are selected by ``stage`` [...] (states of other stages get 0)."""
    out = jnp.zeros(jnp.shape(stage), networks.dtype)
    for s in stages:
        out = jnp.where(stage == s, stage_value(networks, critic_params, s, nodes, node_mask, body_index), out)
    return out
