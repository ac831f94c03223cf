"""The morphology pytree and the pure-JAX design edits (docs/environments.md, design space).

A `Morphology` is a fixed-size pytree over a template's N nodes. Edits are jittable and vmappable; the
template is static (closed over). Invariant: a node exists only if its parent exists.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
from flax import struct

from morphologies.template import NUM_ATTRS, Template

NOOP, ADD, REMOVE = 0, 1, 2  # skeleton op per node (docs/environments.md, design space); the policy's 3 categories


@struct.dataclass
class Morphology:
    """One body inside a template.

    exists: bool [N], which nodes are part of the body.
    theta: float [N, 5], the normalised design vector in theta units, folded into [-1, 1] (docs/environments.md,
      design space); padded slots (``template.attr_mask`` False) stay 0.
    order: int32 [N], creation order = position in the reference's body list (initial nodes in XML
      pre-order, new nodes appended); decides sibling ordinals, hence the tree-path body index.
    next_order: int32 [], the order key the next created node gets.
    """

    exists: jax.Array
    theta: jax.Array
    order: jax.Array
    next_order: jax.Array


def initial_morphology(template: Template) -> Morphology:
    """The task's initial body; absent nodes already carry the theta they would get as clones."""
    return Morphology(
        exists=jnp.asarray(template.initial),
        theta=jnp.asarray(template.theta0, jnp.float32 if not jax.config.jax_enable_x64 else jnp.float64),
        order=jnp.asarray(np.where(template.initial, template.initial_order, template.num_nodes), jnp.int32),
        next_order=jnp.asarray(int(template.initial.sum()), jnp.int32),
    )


def num_children(template: Template, exists: jax.Array) -> jax.Array:
    """int32 [N]: number of existing children of every node."""
    ch = jnp.asarray(template.children)
    return jnp.sum(jnp.where(ch >= 0, exists[jnp.maximum(ch, 0)], False), axis=1).astype(jnp.int32)


def apply_skeleton(template: Template, morph: Morphology, ops: jax.Array) -> Morphology:
    """One skeleton step: per-node ops 0 = no-op, 1 = add child, 2 = remove (docs/environments.md, design space).

    The reference processes a snapshot of the body list in order, checking permissions as it goes. Its body
    list always holds parents before their children (children are created later), so an op of node i can only
    be affected by edits of nodes listed before i, and those are never i's children: "add" sees the snapshot's
    child count, "remove" the snapshot's leaf status. Evaluating every permission on the snapshot is therefore
    exact. Invalid ops are ignored; bodies created in this step get no op.
    """
    n = template.num_nodes
    depth = jnp.asarray(template.depth)
    exists = morph.exists
    nchild = num_children(template, exists)

    can_add = exists & (ops == ADD) & (depth >= 1) & (depth < template.max_depth - 1) & (nchild < template.max_children)
    remove = exists & (ops == REMOVE) & (depth >= 2) & (nchild == 0)

    # New child of an adding node B: its first free child slot; a clone of B (theta copied), appended to the
    # body list after all existing nodes, in the body-list order of the adding parents.
    ch = jnp.asarray(template.children[:, : template.max_children])
    free = (ch >= 0) & ~exists[jnp.maximum(ch, 0)]
    first_free = jnp.argmax(free, axis=1)
    new_child = jnp.where(can_add, ch[jnp.arange(n), first_free], -1)
    # rank of each adding parent in body-list order
    before = (morph.order[None, :] < morph.order[:, None]) & can_add[None, :]
    rank = jnp.sum(before, axis=1).astype(jnp.int32)

    target = jnp.where(can_add, new_child, n)  # n = dropped by the scatter
    created = jnp.zeros(n, bool).at[target].set(True, mode="drop")
    new_theta = morph.theta.at[target].set(morph.theta, mode="drop")
    new_order = morph.order.at[target].set(morph.next_order + rank, mode="drop")

    exists = (exists & ~remove) | created
    new_order = jnp.where(exists, new_order, n)
    return Morphology(
        exists=exists,
        theta=new_theta,
        order=new_order,
        next_order=morph.next_order + jnp.sum(can_add).astype(jnp.int32),
    )


def fold(theta: jax.Array) -> jax.Array:
    """theta -> arcsin(sin(theta*pi/2))/(pi/2): the projected value the reference observes (docs/environments.md,
    design space)."""
    return jnp.arcsin(jnp.clip(jnp.sin(theta * (jnp.pi / 2)), -1.0, 1.0)) / (jnp.pi / 2)


def apply_attributes(template: Template, morph: Morphology, delta: jax.Array) -> Morphology:
    """The attribute step theta <- fold(theta + a) on existing nodes' real slots (docs/environments.md, design
    space)."""
    mask = jnp.asarray(template.attr_mask) & morph.exists[:, None]
    theta = jnp.where(mask, fold(morph.theta + delta), morph.theta)
    return morph.replace(theta=theta)


def physical_params(template: Template, morph: Morphology) -> jax.Array:
    """float [N, 5]: the sin mapping theta -> physical value in [lo, hi] (docs/environments.md, design space)."""
    lo = jnp.asarray(template.attr_lo, morph.theta.dtype)
    hi = jnp.asarray(template.attr_hi, morph.theta.dtype)
    u = jnp.sin(morph.theta * (jnp.pi / 2))
    return lo + (u + 1.0) * (hi - lo) / 2


def sibling_ordinal(template: Template, morph: Morphology) -> jax.Array:
    """int32 [N]: 1-based position of each existing node among its parent's existing children, by creation."""
    parent = jnp.asarray(template.parent)
    same = (parent[:, None] == parent[None, :]) & morph.exists[None, :]
    earlier = morph.order[None, :] < morph.order[:, None]
    return jnp.where(morph.exists, 1 + jnp.sum(same & earlier, axis=1), 0).astype(jnp.int32)


def body_index(template: Template, morph: Morphology) -> jax.Array:
    """int32 [N]: the tree-path body index (docs/environments.md, observations).

    A body's name is str(ordinal) + parent's name (the root is "0" and contributes nothing); the index is that
    name read as an integer in base ``template.index_base``: sum over the ancestors a at depth d >= 1 of
    ordinal(a) * base**(d-1). Absent nodes get 0.
    """
    ordinal = sibling_ordinal(template, morph)
    anc = jnp.asarray(template.ancestors)  # [N, max_depth]
    idx = jnp.zeros(template.num_nodes, jnp.int32)
    for d in range(1, template.max_depth):
        a = anc[:, d]
        idx = idx + jnp.where(a >= 0, ordinal[jnp.maximum(a, 0)], 0) * template.index_base ** (d - 1)
    return jnp.where(morph.exists, idx, 0)


def body_names(template: Template, morph: Morphology) -> list:
    """Host-side reference body names ("0", "1", "21", ...) per node; None for absent nodes."""
    ordinal = np.asarray(sibling_ordinal(template, morph))
    exists = np.asarray(morph.exists)
    names = []
    for i in range(template.num_nodes):
        if not exists[i]:
            names.append(None)
        elif template.parent[i] < 0:
            names.append("0")
        else:
            p = names[template.parent[i]]
            names.append(str(ordinal[i]) + ("" if p == "0" else p))
    return names


def body_list(template: Template, morph: Morphology) -> list:
    """Host-side: existing node ids in the reference's body-list order (creation order)."""
    exists = np.asarray(morph.exists)
    order = np.asarray(morph.order)
    return [int(i) for i in np.argsort(order, kind="stable") if exists[i]]


def random_morphology(
    template: Template,
    key: jax.Array,
    num_skeleton_steps: int = 5,
    p_ops: tuple = (0.5, 0.35, 0.15),
    attribute_scale: float = 0.5,
) -> Morphology:
    """A random valid body: ``num_skeleton_steps`` random skeleton steps, then one random attribute step.

    ``p_ops`` are the probabilities of no-op / add / remove per node; attribute deltas are N(0, scale^2).
    Jittable and vmappable over ``key``.
    """
    morph = initial_morphology(template)
    keys = jax.random.split(key, num_skeleton_steps + 1)
    logits = jnp.log(jnp.asarray(p_ops))
    for t in range(num_skeleton_steps):
        ops = jax.random.categorical(keys[t], logits, shape=(template.num_nodes,))
        morph = apply_skeleton(template, morph, ops)
    delta = attribute_scale * jax.random.normal(keys[-1], (template.num_nodes, NUM_ATTRS), morph.theta.dtype)
    return apply_attributes(template, morph, delta)


def check_invariants(template: Template, morph: Morphology) -> None:
    """Host-side assertions of the morphology invariants (used by the tests)."""
    exists = np.asarray(morph.exists)
    parent = template.parent
    assert exists[0], "the root must exist"
    for i in range(1, template.num_nodes):
        if exists[i]:
            assert exists[parent[i]], f"node {i} exists but its parent {parent[i]} does not"
    assert np.all(np.abs(np.asarray(morph.theta)) <= 1.0 + 1e-6)
    assert np.all(np.asarray(morph.theta)[~template.attr_mask] == 0.0)
