"""Morphology priors (the reference's ``morph_prior``, docs/algorithm.md, morphology priors): a new run's leader
networks (skeleton and attribute policies) and design critics (skeleton and attribute critics) start from another
run's parameters, everything else fresh.

Every parameter's shape is fixed by the networks (docs/algorithm.md, networks) except each input projection's rows,
one per column of the node row it reads: the policies read [depth one-hot | design], the critics the full row
[depth one-hot | sim | design] (docs/environments.md, observations). A parameter of equal shape is copied, as the
reference's non-strict load does. An input projection whose rows differ is mapped column by column where both rows'
columns are named (`envs_mjx.tasks.SIM_COLUMNS`): a target column takes the prior's row of the same name, a column
the prior lacks starts at zero, so the network first computes the prior's function of the features both tasks share.
Crawler -> Pusher: the policies read 9 columns in both, the design critics 22 and 26; the pusher's four extra sim
columns (the cube's offset and an always-zero one) start at zero. Anything else that differs is a `PriorError`.
"""

from __future__ import annotations

import jax
import numpy as np

from envs_mjx.tasks import SIM_COLUMNS
from envs_mjx.types import ObsSpec

# (group, network) of the parameters a prior carries: θ_L and the design critics; the reference's keys ``skel_*``
# and ``attr_*`` of its policy and critic
PRIOR_NETWORKS = (("leader", "skeleton"), ("leader", "attribute"), ("critic", "skeleton"), ("critic", "attribute"))
INPUT_KERNEL = "['transformer']['input_proj']['kernel']"  # the one parameter with a row per input column


class PriorError(ValueError):
    """A prior whose parameters do not fit the run (reported to CLI users as a one-line error)."""


def row_columns(spec: ObsSpec, body: str) -> tuple | None:
    """The names of a node row's columns (docs/environments.md, observations), None where the body's sim columns
    are not named: depth one-hot, sim, design."""
    sim = SIM_COLUMNS.get(body)
    if sim is None or len(sim) != spec.sim_dim:
        return None
    return tuple(f"depth{i}" for i in range(spec.depth_dim)) + sim + tuple(f"design{i}" for i in range(spec.design_dim))


def network_columns(spec: ObsSpec, body: str, group: str) -> tuple | None:
    """The names of the columns a network of ``group`` reads: the design columns for the leader's policies (always
    named), the full row for the critics (None where it is not named)."""
    if group == "leader":
        return tuple(f"depth{i}" for i in range(spec.depth_dim)) + tuple(f"design{i}" for i in range(spec.design_dim))
    return row_columns(spec, body)


def spec_of_params(prior: dict) -> ObsSpec:
    """The row layout a prior's networks were built for, read off its input projections: the policies' rows are
    depth + design columns (design 5, `ObsSpec`), the critics' the whole row."""
    design = ObsSpec(0, 0, 0).design_dim
    policy = prior[f"['leader']['skeleton']{INPUT_KERNEL}"].shape[0]
    critic = prior[f"['critic']['skeleton']{INPUT_KERNEL}"].shape[0]
    return ObsSpec(num_nodes=0, depth_dim=policy - design, sim_dim=critic - policy, design_dim=design)


def column_map(src: tuple, dst: tuple) -> np.ndarray:
    """For each target column the index of the prior's column of the same name, -1 where the prior has none."""
    where = {name: i for i, name in enumerate(src)}
    return np.asarray([where.get(name, -1) for name in dst])


def _mapped_kernel(key: str, src: np.ndarray, dst_shape: tuple, src_cols, dst_cols) -> np.ndarray:
    """The prior's input projection ``src`` [in_src, F] with its rows moved to the target's columns (zero rows for
    the columns it lacks); a PriorError where the columns are not named or the widths differ."""
    named = src_cols is not None and dst_cols is not None
    if not named or (src.shape[0], dst_shape[0]) != (len(src_cols), len(dst_cols)) or src.shape[1:] != dst_shape[1:]:
        raise PriorError(
            f"the prior's {key} is {list(src.shape)}, this run needs {list(dst_shape)}, and no column mapping between "
            "the two tasks' node rows is known"
        )
    m = column_map(src_cols, dst_cols)
    out = np.zeros(dst_shape, src.dtype)
    out[m >= 0] = src[m[m >= 0]]
    return out


def transplant(target: dict, prior: dict, src: tuple, dst: tuple) -> tuple[dict, list]:
    """``target`` ({"leader", "critic"} parameter trees of one seed) with the `PRIOR_NETWORKS` taken from ``prior``
    ({tree path: array} of one seed, the learner file's keys). ``src`` and ``dst``: (ObsSpec, body) of the prior's
    task and of this run's. Returns (the new trees, the tree paths whose rows were mapped column by column)."""
    new, mapped = {g: dict(target[g]) for g in ("leader", "critic")}, []
    for group, net in PRIOR_NETWORKS:
        cols = (network_columns(*src, group), network_columns(*dst, group))
        leaves, treedef = jax.tree_util.tree_flatten_with_path(target[group][net])
        out = []
        for path, x in leaves:
            key = f"['{group}']['{net}']{jax.tree_util.keystr(path)}"
            if key not in prior:
                raise PriorError(f"the prior has no {key}")
            p = np.asarray(prior[key])
            if p.shape != tuple(x.shape):
                if not key.endswith(INPUT_KERNEL):
                    raise PriorError(f"the prior's {key} is {list(p.shape)}, this run needs {list(x.shape)}")
                p = _mapped_kernel(key, p, tuple(x.shape), *cols)
                mapped.append(key)
            out.append(p.astype(x.dtype))
        new[group][net] = jax.tree_util.tree_unflatten(treedef, out)
    return new, mapped
