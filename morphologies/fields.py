"""Morphology -> the per-env array fields of the padded template's `mjx.Model` (docs/physics.md, what MJX can batch).

MuJoCo derives masses, inertias, centres of mass, sub-tree masses, inverse weights and bounding radii when it
compiles a model; MJX never recomputes them, so `to_model_fields` does, in JAX, for the morphology's body.
Absent nodes are made physically inert (docs/physics.md, absent nodes: measured as the only exact option): zero mass and
inertia (a massless subtree adds exact zeros to the mass matrix couplings, bias and gravity forces, so its dofs
decouple), joints keep their armature (a non-singular mass matrix), geoms get a large negative margin and
bounding radius (never in contact, never picked by a broadphase cap), motors gear 0.
"""

from __future__ import annotations

import dataclasses
import functools

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
from mujoco import mjx

from morphologies import worlds
from morphologies.geometry import capsule_frame, capsule_mass_inertia, geometry, sphere_mass_inertia
from morphologies.mjcf import padded_node_name, to_mjcf
from morphologies.morphology import Morphology, physical_params
from morphologies.template import Template

ABSENT_MARGIN = -1.0e4  # geom margin/rbound of absent nodes: dist - margin > 0 always, so never a contact

# the fields `to_model_fields` returns (all full-size arrays of the padded model)
FIELDS = (
    "body_pos",
    "body_mass",
    "body_inertia",
    "body_ipos",
    "body_iquat",
    "body_subtreemass",
    "body_invweight0",
    "dof_invweight0",
    "geom_size",
    "geom_pos",
    "geom_quat",
    "geom_rbound",
    "geom_aabb",
    "geom_margin",
    "actuator_gear",
    "actuator_acc0",
)


@dataclasses.dataclass(frozen=True, eq=False)
class PaddedModel:
    """The compiled padded template and the static ids of every node in it."""

    mj_model: mujoco.MjModel
    body: np.ndarray  # [N] body id of node i
    geom: np.ndarray  # [N] geom id
    jnt: np.ndarray  # [N] hinge joint id (root: its first joint)
    dof: np.ndarray  # [N] dof address of the node's hinge (root: -1)
    qpos: np.ndarray  # [N] qpos address of the node's hinge (root: -1)
    actuator: np.ndarray  # [N] actuator id (root: -1)
    root_qpos: np.ndarray  # qpos addresses of the root joints
    root_dof: np.ndarray  # dof addresses of the root joints
    robot_dofs: np.ndarray  # [nv] bool: dof belongs to the robot (not e.g. the pusher cube)
    terrain_geoms: np.ndarray  # geom ids of the movable terrain boxes (may be empty)
    cube_qpos: np.ndarray  # qpos addresses of the pusher cube's x/y slides (empty elsewhere)
    cube_dof: np.ndarray


@functools.lru_cache(maxsize=None)
def padded_model(template: Template) -> PaddedModel:
    """Compile the padded template (every node present) once per template."""
    m = mujoco.MjModel.from_xml_string(to_mjcf(template, padded=True))
    n = template.num_nodes

    def ids(kind, fmt):
        return np.array([mujoco.mj_name2id(m, kind, fmt(i)) for i in range(n)], np.int32)

    body = ids(mujoco.mjtObj.mjOBJ_BODY, padded_node_name)
    geom = ids(mujoco.mjtObj.mjOBJ_GEOM, lambda i: padded_node_name(i) + "_geom")
    jnt = ids(mujoco.mjtObj.mjOBJ_JOINT, lambda i: padded_node_name(i) + "_joint" if i else "0_joint")
    act = ids(mujoco.mjtObj.mjOBJ_ACTUATOR, lambda i: padded_node_name(i) + "_joint" if i else "none")
    act[0] = -1
    assert (body == np.arange(n) + 1).all(), "padded model must keep template order"
    dof = np.where(np.arange(n) > 0, m.jnt_dofadr[jnt], -1).astype(np.int32)
    qpos = np.where(np.arange(n) > 0, m.jnt_qposadr[jnt], -1).astype(np.int32)
    root_j = [j for j in range(m.njnt) if m.jnt_bodyid[j] == body[0]]
    root_qpos = np.concatenate([np.arange(m.jnt_qposadr[j], m.jnt_qposadr[j] + _nq(m.jnt_type[j])) for j in root_j])
    root_dof = np.concatenate([np.arange(m.jnt_dofadr[j], m.jnt_dofadr[j] + _nv(m.jnt_type[j])) for j in root_j])
    robot_bodies = set(body.tolist())
    robot_dofs = np.array([m.dof_bodyid[v] in robot_bodies for v in range(m.nv)])
    terr = [
        mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"terrain{k}")
        for k in range(worlds.TERRAIN_WINDOW.get(template.world, 0))
    ]
    cube = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in ("cube_slide", "cube_slide2")]
    cube = [j for j in cube if j >= 0]
    return PaddedModel(
        m,
        body,
        geom,
        jnt,
        dof,
        qpos,
        act,
        root_qpos.astype(np.int32),
        root_dof.astype(np.int32),
        robot_dofs,
        np.asarray(terr, np.int32),
        np.asarray([m.jnt_qposadr[j] for j in cube], np.int32),
        np.asarray([m.jnt_dofadr[j] for j in cube], np.int32),
    )


def _nq(t):
    return {int(mujoco.mjtJoint.mjJNT_FREE): 7, int(mujoco.mjtJoint.mjJNT_BALL): 4}.get(int(t), 1)


def _nv(t):
    return {int(mujoco.mjtJoint.mjJNT_FREE): 6, int(mujoco.mjtJoint.mjJNT_BALL): 3}.get(int(t), 1)


def mjx_model(template: Template) -> mjx.Model:
    """The padded template as an `mjx.Model` (dtype follows ``jax_enable_x64``); cached per template/dtype."""
    return _mjx_model(template, bool(jax.config.jax_enable_x64))


@functools.lru_cache(maxsize=None)
def _mjx_model(template: Template, x64: bool) -> mjx.Model:
    with jax.ensure_compile_time_eval():  # concrete arrays even when first called while tracing
        return mjx.put_model(padded_model(template).mj_model)


def to_model_fields(template: Template, morph: Morphology, payload=None) -> dict:
    """Every body-dependent array field of the padded `mjx.Model` for this morphology (jittable, vmappable).

    Returns full-size arrays keyed by field name (`FIELDS`); apply them with ``model.replace(**fields)``.
    Verified against MuJoCo's own compile of ``to_mjcf(template, morph)`` in tests/test_morphologies.py.
    ``payload`` (kg, a traced scalar; None: none) is a point mass at the root body's origin (`root_payload`), in
    the sub-tree masses and inverse weights like the body's own mass.
    """
    pm = padded_model(template)
    base = mjx_model(template)
    dtype = base.body_mass.dtype
    exists = morph.exists
    ex = exists.astype(dtype)
    params = physical_params(template, morph.replace(theta=morph.theta.astype(dtype)))
    geo = geometry(jnp, template, params)
    ph = template.physics

    # --- geoms: capsule frames, sizes, bounding radii (the ant root: a fixed sphere at the origin)
    gpos, gquat, half = capsule_frame(jnp, geo["cap_from"], geo["cap_to"])
    radius = geo["radius"]
    mass, inertia = capsule_mass_inertia(jnp, ph.geom_density, radius, half)
    rbound = radius + half
    size = jnp.stack([radius, half, jnp.zeros_like(radius)], axis=1)
    aabb_half = jnp.stack([radius, radius, radius + half], axis=1)
    if template.body.kind == "ant":
        m0, i0 = sphere_mass_inertia(ph.geom_density, template.body.root_size)
        gpos = gpos.at[0].set(0.0)
        gquat = gquat.at[0].set(jnp.asarray([1.0, 0.0, 0.0, 0.0], dtype))
        mass = mass.at[0].set(m0)
        inertia = inertia.at[0].set(i0)
        rbound = rbound.at[0].set(template.body.root_size)
        size = size.at[0].set(jnp.asarray([template.body.root_size, 0.0, 0.0], dtype))
        aabb_half = aabb_half.at[0].set(template.body.root_size)
    mass = mass * ex
    inertia = inertia * ex[:, None]
    ipos = gpos  # one geom per body: its centre is the body COM
    if payload is not None:
        mass, inertia, ipos = root_payload(mass, inertia, gpos, jnp.asarray(payload, dtype))

    b, g = pm.body, pm.geom
    f = {}
    f["body_pos"] = base.body_pos.at[b].set(geo["body_pos"])
    f["body_mass"] = base.body_mass.at[b].set(mass)
    f["body_inertia"] = base.body_inertia.at[b].set(inertia)
    f["body_ipos"] = base.body_ipos.at[b].set(ipos)
    f["body_iquat"] = base.body_iquat.at[b].set(gquat)  # principal axes = the capsule frame
    f["geom_pos"] = base.geom_pos.at[g].set(gpos)
    f["geom_quat"] = base.geom_quat.at[g].set(gquat)
    f["geom_size"] = base.geom_size.at[g].set(size)
    f["geom_rbound"] = base.geom_rbound.at[g].set(jnp.where(exists, rbound, ABSENT_MARGIN))
    f["geom_aabb"] = base.geom_aabb.at[g].set(jnp.concatenate([jnp.zeros_like(aabb_half), aabb_half], axis=1))
    f["geom_margin"] = base.geom_margin.at[g].set(jnp.where(exists, ph.geom_margin, ABSENT_MARGIN))
    gear = jnp.where(exists, geo["gear"], 0.0)
    a = pm.actuator[1:]
    f["actuator_gear"] = base.actuator_gear.at[a, 0].set(gear[1:])

    # --- sub-tree masses (bodies are in tree order; world = everything)
    desc = jnp.asarray(template.descendants, dtype)
    f["body_subtreemass"] = base.body_subtreemass.at[b].set(desc @ mass).at[0].set(jnp.sum(f["body_mass"]))

    # --- inverse weights at qpos0 (MuJoCo's mj_setConst): need the mass matrix of this body
    inv = _inverse_weights(template, base.replace(**f), pm)
    f.update(inv)
    return f


def root_payload(mass, inertia, com, payload):
    """(mass [N], principal inertia [N, 3], centre of mass [N, 3]) with a point mass ``payload`` at the root body's
    origin, the paper's "extra mass attached to the root link" (appendix, payload constraint).

    The root's origin lies on its geom's axis (the capsule runs along the bone through the origin; the ant family's
    sphere is centred on it), the principal z axis. The combined body's centre moves towards the origin,
    c' = m c / (m + M), and by the parallel-axis theorem its inertia about c' gains the reduced mass times the squared
    distance, m M |c|^2 / (m + M), about the two axes across the bone; the axial one and the principal frame stay.
    So on the crawler's sphere root (c = 0) the payload adds mass only."""
    m0 = mass[0]
    total = m0 + payload
    c = com[0]
    shift = m0 * payload * jnp.sum(c**2) / total
    inertia = inertia.at[0].add(shift * jnp.asarray([1.0, 1.0, 0.0], inertia.dtype))
    return mass.at[0].set(total), inertia, com.at[0].set(c * (m0 / total))


def _inverse_weights(template: Template, m: mjx.Model, pm: PaddedModel) -> dict:
    """body_invweight0, dof_invweight0, actuator_acc0 as MuJoCo's mj_setConst computes them at qpos0."""
    d = mjx.make_data(m)
    d = mjx.kinematics(m, d)
    d = mjx.com_pos(m, d)
    d = mjx.crb(m, d)
    mass_matrix = mjx.full_m(m, d)
    minv = jnp.linalg.inv(mass_matrix)
    minval = mujoco.mjMINVAL

    def body_w(bid):
        jacp, jacr = mjx.jac(m, d, d.xipos[bid], bid)  # [nv, 3] each
        j = jnp.concatenate([jacp, jacr], axis=1).T  # [6, nv]
        a = j @ minv @ j.T
        tran = jnp.trace(a[:3, :3]) / 3
        rot = jnp.trace(a[3:, 3:]) / 3
        # if one is zero, use the other (degenerate constraints), as MuJoCo >= 3.3 does
        tran_f = jnp.where((tran < minval) & (rot > minval), rot, tran)
        rot_f = jnp.where((rot < minval) & (tran > minval), tran, rot)
        return jnp.stack([tran_f, rot_f])

    bw = jax.vmap(body_w)(jnp.asarray(pm.body))
    body_inv = m.body_invweight0.at[pm.body].set(bw)

    diag = jnp.diag(minv)
    dof_inv = m.dof_invweight0
    hinge = pm.dof[1:]
    dof_inv = dof_inv.at[hinge].set(diag[hinge])
    rd = pm.root_dof
    if template.body.kind == "ant":  # free joint: average translational / rotational blocks
        dof_inv = dof_inv.at[rd[:3]].set(jnp.mean(diag[rd[:3]])).at[rd[3:]].set(jnp.mean(diag[rd[3:]]))
    else:
        dof_inv = dof_inv.at[rd].set(diag[rd])

    # actuator_acc0 = |M^-1 moment| with the motor's moment arm = gear on its dof
    gear = m.actuator_gear[pm.actuator[1:], 0]
    acc0 = jnp.abs(gear) * jnp.sqrt(jnp.sum(minv[:, hinge] ** 2, axis=0))
    act_acc0 = m.actuator_acc0.at[pm.actuator[1:]].set(acc0)
    return {"body_invweight0": body_inv, "dof_invweight0": dof_inv, "actuator_acc0": act_acc0}


def apply_fields(model: mjx.Model, fields: dict) -> mjx.Model:
    """The padded model with this body's fields (inside jit/vmap the result is a per-env model)."""
    return model.replace(**fields)
