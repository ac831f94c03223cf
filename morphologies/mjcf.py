"""MJCF export: a morphology as a standalone MuJoCo model in local coordinates (docs/environments.md, tasks).

The same writer produces the padded template model (every node present, named by template slot) that MJX
batches, and the concrete body (only existing nodes, named as the reference names them: "0", "1", "21", ...)
that tests compare against and users open in the MuJoCo viewer.
"""

from __future__ import annotations

import numpy as np

from morphologies import worlds
from morphologies.geometry import geometry
from morphologies.morphology import Morphology, body_list, body_names, initial_morphology
from morphologies.template import Template


def _f(x) -> str:
    return " ".join(f"{float(v):.17g}" for v in np.atleast_1d(x))


def padded_node_name(i: int) -> str:
    """Body name of node i in the padded template model."""
    return f"node{i}"


def to_mjcf(
    template: Template, morph: Morphology | None = None, *, padded: bool = False, whole_terrain: bool = False
) -> str:
    """The body as an MJCF string.

    ``padded=False`` (default): only the existing nodes, children in creation order, bodies named as in the
    reference ("0", "1", "21", ...), joints "<body>_joint", motors named after their joint.
    ``padded=True``: every template node (absent ones too, with their clone geometry), bodies "node<i>" in
    template order, so MuJoCo body id = node + 1. This is the model MJX batches over.
    ``whole_terrain``: every box of a terrain course, static, instead of the window that the env moves along
    with the robot (``morphologies.worlds.floor_xml``): for a viewer, or for another engine.
    """
    if padded and whole_terrain:
        raise ValueError("whole_terrain is for a standalone body: the padded model keeps the env's terrain window")
    if morph is None and padded:  # plain numpy: this also runs while a jitted caller is being traced
        theta = np.asarray(template.theta0, np.float64)
    else:
        morph = initial_morphology(template) if morph is None else morph
        theta = np.asarray(morph.theta, np.float64)
    # the sin mapping of physical_params, in float64 numpy for an exact export
    u = np.sin(theta * (np.pi / 2))
    params = template.attr_lo + (u + 1.0) * (template.attr_hi - template.attr_lo) / 2
    geo = geometry(np, template, params)
    ph = template.physics

    if padded:
        nodes = list(range(template.num_nodes))
        names = [padded_node_name(i) for i in nodes]
    else:
        nodes = body_list(template, morph)
        names = body_names(template, morph)
    include = set(nodes)
    # children in body-list order (creation order) under each parent
    kids = {i: [] for i in nodes}
    for i in nodes:
        p = int(template.parent[i])
        if p >= 0 and p in include:
            kids[p].append(i)

    lines = []
    w = lines.append
    opt = (
        f'timestep="{ph.timestep:g}" integrator="{ph.integrator}" iterations="{ph.solver_iterations}" '
        f'ls_iterations="{ph.ls_iterations}"'
    )
    if ph.fluid_density or ph.fluid_viscosity:
        opt += f' density="{ph.fluid_density:g}" viscosity="{ph.fluid_viscosity:g}"'
    w(f'<mujoco model="sppo-{template.name}">')
    w('  <compiler angle="degree" inertiafromgeom="true"/>')
    w(f"  <option {opt}/>")
    w("  <default>")
    w(f'    <joint armature="{ph.joint_armature:g}" damping="{ph.joint_damping:g}"/>')
    g = (
        f'contype="1" conaffinity="0" condim="{ph.geom_condim}" density="{ph.geom_density:g}" '
        f'friction="{_f(ph.geom_friction)}" margin="{ph.geom_margin:g}"'
    )
    if ph.geom_solimp is not None:
        g += f' solimp="{_f(ph.geom_solimp)}"'
    if ph.geom_solref is not None:
        g += f' solref="{_f(ph.geom_solref)}"'
    w(f'    <geom {g} rgba="0.8 0.6 0.4 1"/>')
    w('    <motor ctrllimited="true" ctrlrange="-1 1"/>')
    w("  </default>")
    w(worlds.assets_xml(template))
    w("  <worldbody>")
    w('    <light directional="true" pos="0 0 10" dir="0 0 -1" diffuse="0.8 0.8 0.8"/>')
    w(worlds.floor_xml(template, whole_terrain))

    def body_xml(i: int, indent: str) -> None:
        name = names[i]
        w(f'{indent}<body name="{name}" pos="{_f(geo["body_pos"][i])}">')
        if i == 0:
            for j in _root_joints(template):
                w(f"{indent}  {j}")
        else:
            lo, hi = template.joint_range[i]
            w(
                f'{indent}  <joint name="{name}_joint" type="hinge" pos="0 0 0" axis="{_f(template.joint_axis[i])}" '
                f'limited="true" range="{lo:g} {hi:g}"/>'
            )
        fr = template.body.root_friction if i == 0 else template.body.limb_friction
        fr = "" if fr is None else f' friction="{fr:g}"'
        if i == 0 and template.body.kind == "ant":
            w(f'{indent}  <geom name="{name}_geom" type="sphere" pos="0 0 0" size="{_f(geo["radius"][0])}"{fr}/>')
        else:
            w(
                f'{indent}  <geom name="{name}_geom" type="capsule" fromto="{_f(geo["cap_from"][i])} '
                f'{_f(geo["cap_to"][i])}" size="{_f(geo["radius"][i])}"{fr}/>'
            )
        for c in kids[i]:
            body_xml(c, indent + "  ")
        w(f"{indent}</body>")

    body_xml(0, "    ")
    w(worlds.extra_bodies_xml(template))
    w("  </worldbody>")
    excl = worlds.contact_excludes_xml(template)
    if excl:
        w(excl)
    w("  <actuator>")
    for i in nodes:
        if i != 0:
            w(f'    <motor name="{names[i]}_joint" joint="{names[i]}_joint" gear="{_f(geo["gear"][i])}"/>')
    w("  </actuator>")
    w("</mujoco>")
    return "\n".join(x for x in lines if x)


def _root_joints(template: Template) -> list:
    """The root's joints (docs/environments.md, tasks): planar slides + hinge, or a free joint."""
    kind = template.body.kind
    plain = 'armature="0" damping="0" limited="false"'
    if kind == "hopper":
        z = template.body.root_pos[2]
        return [
            f'<joint name="rootx" type="slide" pos="0 0 0" axis="1 0 0" {plain}/>',
            f'<joint name="rootz" type="slide" pos="0 0 0" axis="0 0 1" ref="{z:g}" {plain}/>',
            f'<joint name="0_joint" type="hinge" pos="0 0 0" axis="0 1 0" {plain}/>',
        ]
    if kind == "swimmer":
        arm = f'armature="{template.physics.joint_armature:g}" damping="0" limited="false"'
        return [
            f'<joint name="slider1" type="slide" pos="0 0 0" axis="1 0 0" {arm}/>',
            f'<joint name="slider2" type="slide" pos="0 0 0" axis="0 1 0" {arm}/>',
            f'<joint name="0_joint" type="hinge" pos="0 0 0" axis="0 0 1" {arm}/>',
        ]
    if kind == "ant":
        return ['<joint name="0_joint" type="free" armature="0" damping="0" limited="false"/>']
    raise ValueError(f"unknown body kind {kind!r}")


class ConcreteBody:
    """A morphology compiled on its own (only existing nodes) plus the template-node -> MuJoCo id maps.

    ``body``, ``geom``, ``qpos``, ``dof``, ``actuator``: int arrays [N], -1 for absent nodes (and for the root's
    hinge/motor entries, which it does not have). The reference for padded-vs-concrete tests and the CPU path.
    """

    def __init__(self, template: Template, morph: Morphology):
        import mujoco

        self.template = template
        self.xml = to_mjcf(template, morph)
        self.model = mujoco.MjModel.from_xml_string(self.xml)
        names = body_names(template, morph)
        n = template.num_nodes
        self.body, self.geom, self.qpos, self.dof, self.actuator = (-np.ones(n, np.int32) for _ in range(5))
        obj = mujoco.mjtObj
        for i, name in enumerate(names):
            if name is None:
                continue
            self.body[i] = mujoco.mj_name2id(self.model, obj.mjOBJ_BODY, name)
            self.geom[i] = mujoco.mj_name2id(self.model, obj.mjOBJ_GEOM, name + "_geom")
            if i > 0:
                j = mujoco.mj_name2id(self.model, obj.mjOBJ_JOINT, name + "_joint")
                self.qpos[i] = self.model.jnt_qposadr[j]
                self.dof[i] = self.model.jnt_dofadr[j]
                self.actuator[i] = mujoco.mj_name2id(self.model, obj.mjOBJ_ACTUATOR, name + "_joint")
        self.names = names
