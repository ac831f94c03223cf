"""Transform2Act's GNN policy and critic (Yuan et al., ICLR 2022; docs/algorithm.md, the Transform2Act baseline).

Three stage policies (skeleton, attribute, control) and one critic architecture, each a GNNSimple trunk over the
body tree: a per-node Linear(in -> 64), then 3 GraphConv(64 -> 64, sum aggregation) layers each followed by ReLU.
The edges are the template's parent array in both directions (child <-> parent), kept only where both ends are
real nodes, so a padded node neither sends nor receives a message and its output rows are zero. The policies' heads
are joint-specific MLPs (JSMLP): per-node MLPs 64 -> 128 -> 128 -> out (tanh) whose weights are rows of tables
indexed by the node's tree-path body index, the same index BodyGen embeds (docs/environments.md, observations), so
a joint keeps its weights wherever its slot lies in the padded layout. The critic is the trunk, an MLP
64 -> 512 -> 256 -> 1 (tanh) and the value at the root.

The modules take the `sppo_jax.networks` call signature (nodes [..., N, D], node_mask [..., N], body_index
[..., N]) and are packed into `networks.Networks`, so every function of `sppo_jax.networks` (log-probs, sampling,
values) and the BodyGen update run on them unchanged. The parent array is static (a module field): it is the
task's template tree, and a morphology's edges are the template's edges between its existing nodes.
"""

from __future__ import annotations

import math
from typing import Any

import flax.linen as nn
import jax
import jax.numpy as jnp
import numpy as np

from envs_mjx.types import ObsSpec
from sppo_jax import networks as nets

GNN_HIDDEN = (64, 64, 64)  # T2A design_opt/cfg/*.yml: policy_specs.*_gnn_specs.hdims, value_specs.gnn_specs.hdims
JSMLP_HIDDEN = (128, 128)  # policy_specs.*_index_mlp.hdims (activation tanh: JSMLP's default htype)
VALUE_MLP = (512, 256)  # value_specs.mlp (htype tanh)
MAX_INDEX = 256  # JSMLP's max_index default: rows of the per-joint weight tables
ATTRIBUTE_LOG_STD_INIT = -2.3  # policy_specs.attr_log_std
CONTROL_LOG_STD_INIT = 0.0  # policy_specs.control_log_std, 0 in all four of T2A's task configs


def _uniform(bound: float):
    return lambda key, shape, dtype: jax.random.uniform(key, shape, dtype, -bound, bound)


class Dense(nn.Module):
    """A torch.nn.Linear at PyTorch's default init, weight and bias ~ U(+-1/sqrt(fan_in)), with the bias optional
    (GraphConv's root weight has none)."""

    features: int
    bias: bool = True
    param_dtype: Any = jnp.float32

    @nn.compact
    def __call__(self, x):
        bound = 1.0 / math.sqrt(x.shape[-1])
        y = x @ self.param("kernel", _uniform(bound), (x.shape[-1], self.features), self.param_dtype)
        if self.bias:
            y = y + self.param("bias", _uniform(bound), (self.features,), self.param_dtype)
        return y


def adjacency(parent, node_mask) -> jax.Array:
    """[..., N, N] 0/1 matrix A with A[i, j] = 1 where j is i's parent or child and both are real nodes: the
    T2A body graph (khrylib xml_robot `get_gnn_edges`: one edge each way per parent link, no self loops)."""
    parent = np.asarray(parent)
    n = parent.shape[0]
    a = np.zeros((n, n), np.float32)
    child = np.flatnonzero(parent >= 0)
    a[child, parent[child]] = a[parent[child], child] = 1.0
    real = node_mask.astype(jnp.float32)
    return jnp.asarray(a) * real[..., :, None] * real[..., None, :]


class GraphConv(nn.Module):
    """PyG's GraphConv with sum aggregation: h_i' = W_root h_i + W_rel sum_{j in N(i)} h_j + b (the bias on W_rel)."""

    features: int
    param_dtype: Any = jnp.float32

    @nn.compact
    def __call__(self, h, adj):
        messages = jnp.einsum("...ij,...jd->...id", adj, h)
        rel = Dense(self.features, param_dtype=self.param_dtype, name="lin_rel")(messages)
        return rel + Dense(self.features, bias=False, param_dtype=self.param_dtype, name="lin_root")(h)


class GNNSimple(nn.Module):
    """T2A's GNNSimple: Linear(in -> 64) without activation, then GraphConv -> ReLU per layer of ``GNN_HIDDEN``
    (its ``act`` default; no residual, no concatenated input). Returns [..., N, 64], zero at padded nodes."""

    tree: tuple  # the template's parent array (-1 at the root); flax reserves `parent`
    param_dtype: Any = jnp.float32
    activation: Any = jax.nn.relu  # after each GraphConv (NGE's trunk: tanh, `sppo_jax.evolution`)

    @nn.compact
    def __call__(self, x, node_mask):
        real = node_mask[..., None]
        adj = adjacency(self.tree, node_mask)
        h = Dense(GNN_HIDDEN[0], param_dtype=self.param_dtype, name="in_fc")(jnp.where(real, x, 0))
        for i, width in enumerate(GNN_HIDDEN):
            h = self.activation(GraphConv(width, param_dtype=self.param_dtype, name=f"conv_{i}")(h, adj))
        return jnp.where(real, h, 0)


class IndexLinear(nn.Module):
    """T2A's IndexLinear: node n maps x_n -> x_n W[k_n] + b[k_n] with k_n its body index; tables W [256, in, out],
    b [256, out]. Both drawn from U(+-1/sqrt(in * out)): T2A's kaiming_uniform(a=sqrt 5) on its 3-D weight
    [256, out, in], whose fan-in torch counts as out * in. ``rescale``: weights x 0.1 and a zero bias (its
    ``rescale_linear`` output layer)."""

    features: int
    rescale: bool = False
    param_dtype: Any = jnp.float32

    @nn.compact
    def __call__(self, x, index):
        fan_in = x.shape[-1] * self.features
        bound = 1.0 / math.sqrt(fan_in)
        w = self.param(
            "kernel",
            _uniform(bound * (0.1 if self.rescale else 1.0)),
            (MAX_INDEX, x.shape[-1], self.features),
            self.param_dtype,
        )
        b = self.param(
            "bias",
            nn.initializers.zeros if self.rescale else _uniform(bound),
            (MAX_INDEX, self.features),
            self.param_dtype,
        )
        return jnp.einsum("...i,...io->...o", x, jnp.take(w, index, axis=0)) + jnp.take(b, index, axis=0)


class JSMLP(nn.Module):
    """T2A's joint-specific MLP: IndexLinear -> tanh per ``JSMLP_HIDDEN`` width, then a rescaled IndexLinear to
    ``features``."""

    features: int
    param_dtype: Any = jnp.float32

    @nn.compact
    def __call__(self, h, index):
        for i, width in enumerate(JSMLP_HIDDEN):
            h = jnp.tanh(IndexLinear(width, param_dtype=self.param_dtype, name=f"hidden_{i}")(h, index))
        return IndexLinear(self.features, rescale=True, param_dtype=self.param_dtype, name="out")(h, index)


class GNNPolicy(nn.Module):
    """One stage's T2A policy: GNNSimple on the node-row ``columns`` (None = full row), then a JSMLP head; with
    ``log_std_shape`` also a learnable state-independent log-std (T2A's ``*_action_log_std``). ``tokens`` and
    ``tiles`` are accepted for `networks.Networks.with_tokens` and unused: the GNN runs on the padded layout."""

    tree: tuple  # the template's parent array (-1 at the root); flax reserves `parent`
    columns: tuple | None
    features: int
    log_std_shape: tuple | None = None
    log_std_init: float = 0.0
    param_dtype: Any = jnp.float32
    tokens: int | None = None
    tiles: bool = False
    activation: Any = jax.nn.relu  # the trunk's (`GNNSimple`)

    @nn.compact
    def __call__(self, nodes, node_mask, body_index):
        x = nodes if self.columns is None else nodes[..., np.asarray(self.columns)]
        h = GNNSimple(self.tree, self.param_dtype, self.activation, name="gnn")(x, node_mask)
        out = JSMLP(self.features, self.param_dtype, name="jsmlp")(h, jnp.where(node_mask, body_index, 0))
        out = jnp.where(node_mask[..., None], out, 0)
        if self.log_std_shape is None:
            return out
        return out, self.param(
            "action_log_std", nn.initializers.constant(self.log_std_init), self.log_std_shape, self.param_dtype
        )


class GNNCritic(nn.Module):
    """One stage's T2A critic: GNNSimple on the full row, MLP 64 -> 512 -> 256 (tanh), Linear(256 -> 1) head (x 0.1
    weight, zero bias), the value at node 0, the root: [...]."""

    tree: tuple  # the template's parent array (-1 at the root); flax reserves `parent`
    param_dtype: Any = jnp.float32
    tokens: int | None = None
    tiles: bool = False
    activation: Any = jax.nn.relu  # the trunk's (`GNNSimple`)

    @nn.compact
    def __call__(self, nodes, node_mask, body_index):
        h = GNNSimple(self.tree, self.param_dtype, self.activation, name="gnn")(nodes, node_mask)[..., 0, :]
        for i, width in enumerate(VALUE_MLP):
            h = jnp.tanh(nets.Linear(width, param_dtype=self.param_dtype, name=f"mlp_{i}")(h))
        return nets.Linear(1, head=True, param_dtype=self.param_dtype, name="value_head")(h)[..., 0]


def make_networks(
    obs_spec: ObsSpec,
    parent,
    control_log_std_init: float = CONTROL_LOG_STD_INIT,
    param_dtype: Any = None,
    activation: Any = jax.nn.relu,
) -> nets.Networks:
    """T2A's three stage policies and the stage critic over the template tree ``parent`` [N] (-1 at the root), as
    a `networks.Networks`. Skeleton and attribute policies read the depth and design columns (T2A's attr_fixed +
    design state), the control policy and the critic the whole row; ``param_dtype`` as `networks.make_networks`;
    ``activation`` the trunks' (T2A's ReLU; NGE's tanh, `sppo_jax.evolution`)."""
    dtype = jnp.dtype(jax.dtypes.canonicalize_dtype(jnp.float64) if param_dtype is None else param_dtype)
    parent = tuple(int(p) for p in np.asarray(parent))
    design = tuple(obs_spec.design_columns)
    policy = lambda *a, **kw: GNNPolicy(parent, *a, param_dtype=dtype, activation=activation, **kw)  # noqa: E731
    return nets.Networks(
        obs_spec=obs_spec,
        skeleton=policy(design, nets.NUM_SKELETON_OPS),
        attribute=policy(
            design, obs_spec.design_dim, log_std_shape=(obs_spec.design_dim,), log_std_init=ATTRIBUTE_LOG_STD_INIT
        ),
        control=policy(None, 1, log_std_shape=(), log_std_init=float(control_log_std_init)),
        critic=GNNCritic(parent, dtype, activation=activation),
        dtype=dtype,
    )
