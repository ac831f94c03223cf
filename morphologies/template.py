"""Padded body templates: the largest body tree a task's design space allows (docs/environments.md, design space).

A `Template` is static (plain Python / numpy, hashable by identity): it fixes the node tree that every
morphology of the task lives in, the initial body in local coordinates, the design bounds and the physics
defaults of the task's MJCF. Node order is the pre-order of the full tree (root first); node ``i`` is MuJoCo
body ``i + 1`` of the padded model.
"""

from __future__ import annotations

import dataclasses
import functools
from typing import Mapping

import numpy as np

# The 5-number per-node design vector, same layout in every task (docs/environments.md, design space).
ATTR_NAMES = ("offset_a", "offset_b", "gear", "size", "ext_start")
NUM_ATTRS = len(ATTR_NAMES)
OFFSET, GEAR, SIZE, EXT = slice(0, 2), 2, 3, 4


@dataclasses.dataclass(frozen=True)
class BodySpec:
    """The initial robot of one reference XML, converted to local coordinates (docs/environments.md, tasks)."""

    kind: str  # "hopper" (planar xz root), "ant" (free root + sphere), "swimmer" (planar xy root)
    root_pos: tuple  # world position of the root body
    root_offset: tuple  # physical bone offset of the root (3-vector)
    root_size: float  # capsule radius, or sphere radius for the ant root
    root_ext: float  # capsule ext_start of the root (0 for the sphere)
    root_friction: float | None  # explicit sliding friction of the root geom (None: default class)
    limb_offsets: tuple  # per depth-1 limb: physical bone offset (3-vector)
    limb_axes: tuple  # per depth-1 limb: hinge axis
    limb_range: tuple  # hinge range in degrees (same for all limbs)
    limb_size: float
    limb_gear: float
    limb_friction: float | None


@dataclasses.dataclass(frozen=True)
class Physics:
    """Engine options and defaults of a task's MJCF (docs/environments.md, tasks)."""

    timestep: float
    integrator: str = "RK4"
    frame_skip: int = 4
    joint_armature: float = 1.0
    joint_damping: float = 1.0
    joint_limited: bool = True
    geom_condim: int = 3
    geom_density: float = 1000.0
    geom_friction: tuple = (1.0, 0.5, 0.5)
    geom_margin: float = 0.01
    geom_solimp: tuple | None = None  # None: MuJoCo defaults
    geom_solref: tuple | None = None
    fluid_density: float = 0.0
    fluid_viscosity: float = 0.0
    floor: str = "plane"  # "plane" (colliding), "none" (swimmer's non-colliding plane), "terrain"
    floor_friction: tuple | None = None
    floor_z: float = 0.0
    # MuJoCo's defaults are 100 / 50 with early exit at tolerance 1e-8, which float32 MJX rarely reaches, so
    # batched MJX would always run all 100. Newton converges in a few iterations: 10 changes a 50-step crawler
    # rollout by < 1e-4 m against 100 (measured) at 2.6x the speed.
    solver_iterations: int = 10
    ls_iterations: int = 10


@dataclasses.dataclass(frozen=True, eq=False)
class Template:
    """The full node tree of a task plus everything static about its bodies.

    Arrays (all length N = number of nodes):
      parent (-1 for the root), depth, slot (0-based child slot under the parent), limb (depth-1 ancestor,
      -1 for the root), initial (node exists in the task's initial body), initial_order (body-list position of
      initial nodes), children [N, max_children] (child node per slot, -1 where none), ancestors [N, max_depth]
      (ancestor at each depth, -1 where none), joint_axis [N, 3], joint_range [N, 2] (degrees),
      attr_lo / attr_hi / attr_mask [N, 5] (design bounds and which slots are real), theta0 [N, 5] (the
      design vector a node has in the initial body, or as a clone of its limb).
    """

    name: str
    body: BodySpec
    physics: Physics
    max_depth: int  # max_body_depth: levels 0 .. max_depth - 1
    max_children: int  # max_nchild
    offset_axes: tuple  # (0, 2) for "xz", (0, 1) for "xy"
    no_root_offset: bool
    index_base: int
    bounds: Mapping  # attribute name -> (lo, hi)
    world: str = "plane"  # "plane", "pusher", "swimmer", "gap", "stairs", "stairs-hard"
    parent: np.ndarray = dataclasses.field(default=None, repr=False)
    depth: np.ndarray = dataclasses.field(default=None, repr=False)
    slot: np.ndarray = dataclasses.field(default=None, repr=False)
    limb: np.ndarray = dataclasses.field(default=None, repr=False)
    children: np.ndarray = dataclasses.field(default=None, repr=False)
    ancestors: np.ndarray = dataclasses.field(default=None, repr=False)
    initial: np.ndarray = dataclasses.field(default=None, repr=False)
    initial_order: np.ndarray = dataclasses.field(default=None, repr=False)
    joint_axis: np.ndarray = dataclasses.field(default=None, repr=False)
    joint_range: np.ndarray = dataclasses.field(default=None, repr=False)
    attr_lo: np.ndarray = dataclasses.field(default=None, repr=False)
    attr_hi: np.ndarray = dataclasses.field(default=None, repr=False)
    attr_mask: np.ndarray = dataclasses.field(default=None, repr=False)
    theta0: np.ndarray = dataclasses.field(default=None, repr=False)

    @property
    def num_nodes(self) -> int:
        return int(self.parent.shape[0])

    @property
    def num_limbs(self) -> int:
        return len(self.body.limb_offsets)

    @property
    def descendants(self) -> np.ndarray:
        """bool [N, N]: descendants[i, j] is True when j is i or lies in i's subtree."""
        return _descendants(self.parent)

    def node_path(self, i: int) -> str:
        """A static, human-readable name of node i: "root", "L2", "L2.1", "L2.1.0" (limb, then slots)."""
        if self.parent[i] < 0:
            return "root"
        p = int(self.parent[i])
        if self.parent[p] < 0:
            return f"L{int(self.slot[i]) + 1}"
        return f"{self.node_path(p)}.{int(self.slot[i])}"


def _descendants(parent: np.ndarray) -> np.ndarray:
    n = parent.shape[0]
    d = np.eye(n, dtype=bool)
    for j in range(n):  # pre-order: walk each node's ancestors
        a = parent[j]
        while a >= 0:
            d[a, j] = True
            a = parent[a]
    return d


def normalise(value: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Physical value -> u in [-1, 1] (docs/environments.md, design space)."""
    return 2.0 * (value - lo) / (hi - lo) - 1.0


def demap(u: np.ndarray) -> np.ndarray:
    """u in [-1, 1] -> theta = arcsin(u) / (pi/2), the observed design value (docs/environments.md, design space)."""
    return np.arcsin(np.clip(u, -1.0, 1.0)) / (np.pi / 2)


def build_template(
    name: str,
    body: BodySpec,
    physics: Physics,
    *,
    max_depth: int,
    max_children: int,
    offset_type: str,
    no_root_offset: bool,
    index_base: int,
    bounds: Mapping,
    world: str = "plane",
) -> Template:
    """Build the full tree (root, depth-1 limbs, then ``max_children`` slots per node that may add)."""
    parent, depth, slot, limb = [-1], [0], [0], [-1]

    def grow(node: int, d: int, limb_id: int) -> None:
        # A node at depth d may add children iff 1 <= d < max_depth - 1 (docs/environments.md, design space).
        if not (1 <= d < max_depth - 1):
            return
        for s in range(max_children):
            parent.append(node)
            depth.append(d + 1)
            slot.append(s)
            limb.append(limb_id)
            grow(len(parent) - 1, d + 1, limb_id)

    for k in range(len(body.limb_offsets)):
        parent.append(0)
        depth.append(1)
        slot.append(k)
        limb.append(len(parent) - 1)
        grow(len(parent) - 1, 1, len(parent) - 1)

    parent = np.asarray(parent, np.int32)
    depth = np.asarray(depth, np.int32)
    slot = np.asarray(slot, np.int32)
    limb = np.asarray(limb, np.int32)
    n = parent.shape[0]
    width = max(max_children, len(body.limb_offsets))
    children = -np.ones((n, width), np.int32)
    for i in range(1, n):
        children[parent[i], slot[i]] = i
    ancestors = -np.ones((n, max_depth), np.int32)
    for i in range(n):
        a = i
        while a >= 0:
            ancestors[i, depth[a]] = a
            a = parent[a]

    initial = depth <= 1
    initial_order = np.where(initial, np.cumsum(initial) - 1, -1).astype(np.int32)

    # Joint axes/ranges: a clone keeps its parent's hinge, so every node of a limb has the limb's hinge.
    joint_axis = np.zeros((n, 3))
    joint_range = np.zeros((n, 2))
    for i in range(1, n):
        k = int(slot[limb[i]])
        joint_axis[i] = body.limb_axes[k]
        joint_range[i] = body.limb_range

    names = ATTR_NAMES
    lo = np.array(
        [bounds["offset"][0], bounds["offset"][0], bounds["gear"][0], bounds["size"][0], bounds["ext_start"][0]]
    )
    hi = np.array(
        [bounds["offset"][1], bounds["offset"][1], bounds["gear"][1], bounds["size"][1], bounds["ext_start"][1]]
    )
    attr_lo = np.tile(lo, (n, 1))
    attr_hi = np.tile(hi, (n, 1))
    assert len(names) == NUM_ATTRS
    attr_mask = np.ones((n, NUM_ATTRS), bool)
    attr_mask[0, GEAR] = False  # the root has no motor
    if body.kind == "ant":  # sphere root: no capsule size / ext_start (docs/environments.md, design space)
        attr_mask[0, SIZE] = attr_mask[0, EXT] = False

    axes = {"xz": (0, 2), "xy": (0, 1)}[offset_type]
    theta0 = np.zeros((n, NUM_ATTRS))

    def theta_of(offset, gear, size, ext):
        v = np.array([offset[axes[0]], offset[axes[1]], gear, size, ext])
        return demap(normalise(v, lo, hi))

    theta0[0] = theta_of(body.root_offset, lo[GEAR], body.root_size, body.root_ext) * attr_mask[0]
    for i in range(1, n):
        k = int(slot[limb[i]])
        theta0[i] = theta_of(body.limb_offsets[k], body.limb_gear, body.limb_size, 0.0)

    return Template(
        name=name,
        body=body,
        physics=physics,
        max_depth=max_depth,
        max_children=max_children,
        offset_axes=axes,
        no_root_offset=no_root_offset,
        index_base=index_base,
        bounds=dict(bounds),
        world=world,
        parent=parent,
        depth=depth,
        slot=slot,
        limb=limb,
        children=children,
        ancestors=ancestors,
        initial=initial,
        initial_order=initial_order,
        joint_axis=joint_axis,
        joint_range=joint_range,
        attr_lo=attr_lo,
        attr_hi=attr_hi,
        attr_mask=attr_mask,
        theta0=theta0,
    )


# --------------------------------------------------------------------------------------------------------
# The reference's initial bodies (docs/environments.md), in local coordinates.

_S = 0.70710678118654757  # 1/sqrt(2), the reference XML's 0.7071 axes, normalised exactly

HOPPER = BodySpec(
    kind="hopper",
    root_pos=(0.0, 0.0, 1.25),
    root_offset=(0.0, 0.0, -0.2),
    root_size=0.05,
    root_ext=0.2,
    root_friction=0.9,
    limb_offsets=((0.0, 0.0, -0.45),),
    limb_axes=((0.0, -1.0, 0.0),),
    limb_range=(-360.0, 360.0),
    limb_size=0.05,
    limb_gear=200.0,
    limb_friction=2.0,
)
WALKER = dataclasses.replace(
    HOPPER, limb_offsets=((0.0, 0.0, -0.45),) * 2, limb_axes=((0.0, -1.0, 0.0),) * 2, limb_range=(-180.0, 180.0)
)
GAP = dataclasses.replace(HOPPER, limb_range=(-60.0, 60.0))
ANT = BodySpec(
    kind="ant",
    root_pos=(0.0, 0.0, 0.0),
    root_offset=(0.0, 0.0, 0.0),
    root_size=0.25,
    root_ext=0.0,
    root_friction=None,
    limb_offsets=((0.4, 0.4, 0.0), (-0.4, 0.4, 0.0), (-0.4, -0.4, 0.0), (0.4, -0.4, 0.0)),
    limb_axes=((-_S, _S, 0.0), (-_S, -_S, 0.0), (_S, -_S, 0.0), (_S, _S, 0.0)),
    limb_range=(-30.0, 30.0),
    limb_size=0.08,
    limb_gear=150.0,
    limb_friction=None,
)
SWIMMER = BodySpec(
    kind="swimmer",
    root_pos=(0.0, 0.0, 0.0),
    root_offset=(0.0, -1.0, 0.0),
    root_size=0.08,
    root_ext=0.0,
    root_friction=None,
    limb_offsets=((0.0, -1.0, 0.0),),
    limb_axes=((0.0, 0.0, 1.0),),
    limb_range=(-100.0, 100.0),
    limb_size=0.08,
    limb_gear=150.0,
    limb_friction=None,
)

# The known-optimum task's body (envs_mjx.tasks): a two-capsule swimmer-type chain moving in the horizontal plane
# without fluid or contacts, so that the physics is cheap and the design alone sets the reward.
OPTIMUM = dataclasses.replace(SWIMMER, root_offset=(0.0, -0.5, 0.0), limb_offsets=((0.0, -0.5, 0.0),))

_PLANAR = Physics(  # hopper.xml / walker.xml / gap.xml
    timestep=0.002,
    geom_condim=1,
    geom_density=1000.0,
    geom_friction=(1.0, 0.005, 0.0001),
    geom_margin=0.001,
    geom_solimp=(0.8, 0.8, 0.01),
    geom_solref=(0.02, 1.0),
    floor_friction=(1.0, 0.005, 0.0001),
)
_ANT = Physics(timestep=0.01, geom_condim=3, geom_density=5.0, geom_friction=(1.0, 0.5, 0.5), geom_margin=0.01)
_STAIR = dataclasses.replace(_ANT, timestep=0.002, floor="terrain")
_SWIM = Physics(
    timestep=0.01,
    joint_armature=0.1,
    joint_damping=0.0,
    joint_limited=False,
    geom_condim=1,
    geom_density=1000.0,
    geom_friction=(1.0, 0.005, 0.0001),
    geom_margin=0.001,
    fluid_density=4000.0,
    fluid_viscosity=0.1,
    floor="none",
    floor_z=-0.1,
)

_OPT = dataclasses.replace(_SWIM, integrator="Euler", fluid_density=0.0, fluid_viscosity=0.0)

_B2D = {"offset": (-0.5, 0.5), "size": (0.03, 0.08), "ext_start": (0.0, 0.5), "gear": (20.0, 400.0)}
_B3D = {"offset": (-0.5, 0.5), "size": (0.03, 0.10), "ext_start": (0.0, 0.2), "gear": (20.0, 400.0)}
_BSWIM = {"offset": (-1.5, 1.5), "size": (0.06, 0.20), "ext_start": (0.0, 0.2), "gear": (20.0, 300.0)}


def _task_table() -> dict:
    """Per-config design spaces (docs/environments.md, design space; observations for the index base)."""
    t = {}
    t["cheetah"] = dict(
        body=HOPPER,
        physics=_PLANAR,
        max_depth=4,
        max_children=3,
        offset_type="xz",
        no_root_offset=False,
        index_base=4,
        bounds=_B2D,
    )
    t["crawler"] = dict(
        body=ANT,
        physics=_ANT,
        max_depth=4,
        max_children=2,
        offset_type="xy",
        no_root_offset=True,
        index_base=5,
        bounds=_B3D,
    )
    for level, c in (("regular", 1), ("medium", 2), ("hard", 3)):
        t[f"glider-{level}"] = dict(
            body=WALKER,
            physics=_PLANAR,
            max_depth=3,
            max_children=c,
            offset_type="xz",
            no_root_offset=False,
            index_base=5,
            bounds=_B2D,
        )
        t[f"walker-{level}"] = dict(
            body=WALKER,
            physics=_PLANAR,
            max_depth=4,
            max_children=c,
            offset_type="xz",
            no_root_offset=False,
            index_base=5,
            bounds=_B2D,
        )
    t["swimmer"] = dict(
        body=SWIMMER,
        physics=_SWIM,
        max_depth=4,
        max_children=3,
        offset_type="xy",
        no_root_offset=False,
        index_base=4,
        bounds=_BSWIM,
        world="swimmer",
    )
    t["terraincrosser"] = dict(
        body=GAP,
        physics=dataclasses.replace(_PLANAR, floor="terrain"),
        max_depth=4,
        max_children=3,
        offset_type="xz",
        no_root_offset=False,
        index_base=4,
        bounds=_B2D,
        world="gap",
    )
    t["stepper"] = dict(
        body=ANT,
        physics=_STAIR,
        max_depth=4,
        max_children=2,
        offset_type="xy",
        no_root_offset=True,
        index_base=5,
        bounds=_B3D,
        world="stairs",
    )
    t["stepper-hard"] = dict(
        body=ANT,
        physics=_STAIR,
        max_depth=4,
        max_children=2,
        offset_type="xy",
        no_root_offset=True,
        index_base=5,
        bounds=_B3D,
        world="stairs-hard",
    )
    t["pusher"] = dict(
        body=ANT,
        physics=_ANT,
        max_depth=4,
        max_children=2,
        offset_type="xy",
        no_root_offset=True,
        index_base=5,
        bounds=_B3D,
        world="pusher",
    )
    t["known-optimum"] = dict(
        body=OPTIMUM,
        physics=_OPT,
        max_depth=3,
        max_children=1,
        offset_type="xy",
        no_root_offset=False,
        index_base=4,
        bounds=_BSWIM,
        world="swimmer",
    )
    return t


TASKS = tuple(_task_table())


def template_names() -> tuple:
    return TASKS


def _build(task: str, overrides: Mapping) -> Template:
    spec = dict(_task_table()[task])
    for k, v in overrides.items():
        spec[k] = dataclasses.replace(spec["physics"], **v) if k == "physics" else v
    return build_template(task, **spec)


@functools.lru_cache(maxsize=None)
def _cached_template(task: str, key: str) -> Template:
    return _build(task, eval(key))  # key is the repr of plain literals, made below


def get_template(task: str, **overrides) -> Template:
    """The padded template of a task (``crawler``, ``cheetah``, ...).

    ``overrides`` may replace design-space entries (``max_depth``, ``max_children``, ``bounds``) or physics
    options (``physics={"integrator": "Euler", "solver_iterations": 4}``). Templates are cached: the same
    arguments give the same object, so jitted functions closing over a template are not recompiled.
    """
    table = _task_table()
    if task not in table:
        raise KeyError(f"unknown task {task!r}; valid tasks: {', '.join(table)}")
    bad = set(overrides) - set(table[task])
    if bad:
        raise KeyError(f"unknown template override(s) {sorted(bad)}; valid: {sorted(table[task])}")
    if "physics" in overrides:
        fields = {f.name for f in dataclasses.fields(Physics)}
        unknown = set(overrides["physics"]) - fields
        if unknown:
            raise KeyError(f"unknown physics option(s) {sorted(unknown)}; valid: {sorted(fields)}")
    key = repr({k: (dict(sorted(v.items())) if isinstance(v, Mapping) else v) for k, v in sorted(overrides.items())})
    return _cached_template(task, key)
