"""The world around the robot: floors, the Pusher cube, and the TerrainCrosser / Stepper terrains as boxes.

The reference terrains are heightfields (docs/environments.md, terrains). MJX heightfields need zero contact
margins, differ from CPU MuJoCo by centimetres within 10 steps and are slow (docs/physics.md, heightfields), so here
the same surface profile -- a polyline z(x) extruded along y, including the one-column ramps -- is built from
boxes: one flat box per level/platform/pit and one tilted box per ramp. A fixed number ``TERRAIN_WINDOW`` of these
boxes is placed around the robot (their ``geom_pos``/``geom_quat``/``geom_size`` are per-env model fields, moved by
the env as the robot travels, `terrain_fields`), so the contact count stays small whatever the course length.
"""

from __future__ import annotations

import functools

import numpy as np

from morphologies.template import Template

TERRAIN_WINDOW = {"gap": 12, "stairs": 8, "stairs-hard": 8}
FAR = 1.0e4  # where unused terrain boxes are parked

# gap_terrain.png red channel per column, run-length encoded (docs/environments.md, terrains).
_GAP_RLE = (
    "0-5:0; 6:28; 7-23:246; 24:46; 25-30:0; 31:55; 32-47:246; 48:245; 49:17; 50-55:0; 56:98; 57-72:246; "
    "73:229; 74-80:0; 81:139; 82-97:246; 98:203; 99-105:0; 106:176; 107-122:246; 123:170; 124-130:0; 131:207; "
    "132-147:246; 148:132; 149-155:0; 156:232; 157-172:246; 173:90; 174-179:0; 180:22; 181-197:246; 198:50; "
    "199-204:0; 205:50; 206-222:246; 223:22; 224-229:0; 230:85; 231-246:246; 247:233; 248-254:0; 255:128; "
    "256-271:246; 272:210; 273-279:0; 280:168; 281-296:246; 297:180; 298-304:0; 305:201; 306-321:246; 322:139; "
    "323-329:0; 330:227; 331-346:246; 347:98; 348-353:0; 354:13; 355:244; 356-371:246; 372:58; 373-378:0; "
    "379:43; 380-396:246; 397:31; 398-403:0; 404:74; 405-420:246; 421:238; 422-428:0; 429:118; 430-445:246; "
    "446:215; 447-453:0; 454:158; 455-470:246; 471:186; 472-478:0; 479:192; 480-495:246"
)


def _gap_columns() -> np.ndarray:
    red = np.full(496, -1.0)
    for item in _GAP_RLE.split(";"):
        cols, val = item.strip().split(":")
        a, _, b = cols.partition("-")
        red[int(a) : int(b or a) + 1] = float(val)
    assert (red >= 0).all()
    return red


@functools.lru_cache(maxsize=None)
def terrain_profile(world: str) -> tuple:
    """(x, z, half_width_y) of the terrain surface polyline, or None for worlds without terrain.

    gap: two copies of the PNG profile, x in [-15, 49] and [49, 113], z = -1.5 + 2 R/246 (a vertical step at
    x = 49 where floor1's platform meets floor2's first pit). stairs / stairs-hard: level k of a section at
    z_s + k * rise over 10 columns of 102/511 m (9 flat, 1 ramp), sections chained (docs/environments.md, terrains).
    """
    if world == "gap":
        red = _gap_columns()
        z = -1.5 + 2.0 * red / 246.0
        dx = 64.0 / 495.0
        x1 = -15.0 + dx * np.arange(496)
        x2 = x1 + 64.0
        x = np.concatenate([x1, x2[:1] + 1e-6, x2[1:]])
        zz = np.concatenate([z, z])
        return x, zz, 32.0
    if world in ("stairs", "stairs-hard"):
        elev, nsec, half_y = (20.0, 2, 30.0) if world == "stairs" else (40.0, 4, 100.0)
        z_base = [-0.005, 20.0] if world == "stairs" else [-0.005, 40.0, 80.005, 120.01]
        dx = 102.0 / 511.0
        rise = elev / 50.0
        xs, zs = [], []
        for s in range(nsec):
            x0 = 51.5 + 99.8 * s - 51.0
            cols = np.arange(512)
            level = np.where(cols <= 509, cols // 10, 0)
            x = x0 + dx * cols
            z = z_base[s] + rise * level
            if s + 1 < nsec:  # the next section covers this one's last level and its two zero columns
                keep = x < x0 + 99.8 - 1e-9
                x, z = x[keep], z[keep]
            xs.append(x)
            zs.append(z)
        x = np.concatenate(xs)
        z = np.concatenate(zs)
        return x, z, half_y
    return None


@functools.lru_cache(maxsize=None)
def terrain_boxes(world: str) -> np.ndarray:
    """All boxes of a terrain, sorted by x: float [B, 11] = x_start, x_end, pos(3), quat(4), half x, half z.

    Consecutive vertices at equal height merge into one flat box (top face on the surface, 1 m thick);
    every other polyline segment becomes a box tilted about y whose top face is that segment (0.25 m thick).
    """
    x, z, _ = terrain_profile(world)
    boxes = []
    i = 0
    n = len(x)
    while i < n - 1:
        j = i + 1
        if z[j] == z[i]:
            while j + 1 < n and z[j + 1] == z[i]:
                j += 1
            thick = 1.0
        else:
            thick = 0.25
        xa, xb, za, zb = x[i], x[j], z[i], z[j]
        length = np.hypot(xb - xa, zb - za)
        alpha = np.arctan2(zb - za, xb - xa)
        normal = np.array([-np.sin(alpha), 0.0, np.cos(alpha)])
        centre = np.array([(xa + xb) / 2, 0.0, (za + zb) / 2]) - 0.5 * thick * normal
        beta = -alpha  # rotation about +y taking the box's x axis onto the segment
        quat = np.array([np.cos(beta / 2), 0.0, np.sin(beta / 2), 0.0])
        boxes.append(np.concatenate([[min(xa, xb), max(xa, xb)], centre, quat, [length / 2, thick / 2]]))
        i = j
    return np.asarray(boxes)


def terrain_height(xp, world: str, x, y):
    """Analytic ground height under (x, y): the terrain surface, or the z = 0 plane where there is one.

    Replaces the reference's downward ray (``mjx.ray`` does not hit heightfields, docs/physics.md).
    Outside the terrain: 0 for the stairs (the plane), -inf-like (-100) for the gap course (no ground).
    """
    prof = terrain_profile(world)
    px, pz, half_y = prof
    h = xp.interp(x, xp.asarray(px), xp.asarray(pz), left=np.nan, right=np.nan)
    inside = (xp.abs(y) <= half_y) & ~xp.isnan(h)
    if world == "gap":
        return xp.where(inside, h, -100.0)
    return xp.maximum(xp.where(inside, h, 0.0), 0.0)


def terrain_window(xp, world: str, x):
    """The ``TERRAIN_WINDOW`` boxes nearest to the robot's x: (pos [K, 3], quat [K, 4], size [K, 3]).

    The window starts a few boxes before the one under x. Boxes past the ends are parked far away.
    """
    boxes = terrain_boxes(world)
    k = TERRAIN_WINDOW[world]
    b = boxes.shape[0]
    _, _, half_y = terrain_profile(world)
    pad = np.tile(np.array([[FAR, FAR, FAR, 0.0, -FAR, 1.0, 0.0, 0.0, 0.0, 0.5, 0.5]]), (k, 1))
    table = xp.asarray(np.concatenate([pad, boxes, pad]))
    under = xp.searchsorted(xp.asarray(boxes[:, 1]), x)  # first box ending after x
    # window start in table coordinates (the leading pad shifts box indices by k), a few boxes behind x
    start = xp.clip(under - (k // 2 - 1) + k, 0, b + k)
    return _box_geoms(xp, _take_rows(xp, table, start, k), half_y)


def _box_geoms(xp, rows, half_y):
    """(pos, quat, half-size) of the boxes in rows of the `terrain_boxes` table, ``half_y`` wide along y."""
    size = xp.stack([rows[:, 9], xp.full(rows[:, 9].shape, half_y), rows[:, 10]], axis=1)
    return rows[:, 2:5], rows[:, 5:9], size


def _take_rows(xp, table, start, k):
    if xp is np:
        return table[int(start) : int(start) + k]
    import jax

    return jax.lax.dynamic_slice_in_dim(table, start, k, axis=0)


def box_fields(xp, size, pos=None, quat=None) -> dict:
    """Model fields of box geoms with half-sizes ``size`` [K, 3] (and pose ``pos``/``quat`` when given), including
    the bounding radius and local AABB that MuJoCo's broad and mid phase read: {field name: [K, ...] values}."""
    out = {} if pos is None else {"geom_pos": pos, "geom_quat": quat}
    out["geom_size"] = size
    out["geom_rbound"] = xp.sqrt(xp.sum(size**2, axis=1))
    out["geom_aabb"] = xp.concatenate([xp.zeros_like(size), size], axis=1)
    return out


def terrain_fields(xp, world: str, x, inflate=0.0) -> dict:
    """The terrain window placed under root x ``x`` as box model fields (`box_fields`), numpy or jax.numpy.

    ``inflate`` (scalar or [K]) is added to every half-size: the MJX env's contact-margin workaround
    (docs/contacts.md); CPU MuJoCo uses the boxes as they are.
    """
    pos, quat, size = terrain_window(xp, world, x)
    return box_fields(xp, size + xp.reshape(xp.asarray(inflate), (-1, 1)), pos, quat)


def terrain_geom_ids(model, world: str) -> np.ndarray:
    """int [K]: the geom ids of the terrain window's boxes ("terrain<k>") in a ``mujoco.MjModel``."""
    import mujoco

    names = [f"terrain{k}" for k in range(TERRAIN_WINDOW.get(world, 0))]
    return np.asarray([mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, n) for n in names], int)


def place_terrain(model, geoms, world: str, x) -> None:
    """Move the terrain window of a CPU ``mujoco.MjModel`` (box geom ids ``geoms``) under root x ``x``, in place."""
    for name, value in terrain_fields(np, world, float(x)).items():
        getattr(model, name)[geoms] = value


# ----------------------------------------------------------------------------------------------------------
# MJCF snippets


def assets_xml(template: Template) -> str:
    return (
        "  <asset>\n"
        '    <texture name="grid" type="2d" builtin="checker" rgb1="0.2 0.3 0.4" rgb2="0.1 0.15 0.2" '
        'width="512" height="512"/>\n'
        '    <material name="grid" texture="grid" texrepeat="40 40" reflectance="0.1"/>\n'
        "  </asset>"
    )


# World geoms (floor, terrain boxes, the Pusher cube) carry margin 0. MuJoCo 2.x (the paper's engine) gives a geom
# pair the larger of its two margins, MuJoCo 3.x (CPU and MJX) their sum; the reference's world geoms inherit the
# robot's default margin, and every robot geom has that one margin, so with 0 on the world side both engines give
# every robot-world pair the robot's margin (0.01 m for the ant family, 0.001 m for the planar tasks). Robot geoms
# never collide with each other (conaffinity 0), so no pair has two non-zero margins.
WORLD_MARGIN = 0.0
# The Pusher's cube starts 0.2 m further forward than in pusher.xml (rear face at x = 0.4, not 0.2). In the
# reference's start state the two +x legs reach 0.28 m into the cube; MuJoCo 2.x's capsule-box test reports a
# capsule whose segment lies inside a box at the capsule's radius (0.08 m deep), so the reference robot is pushed
# back softly, where MuJoCo 3.x (CPU and MJX) reports the true 0.28 m and flings it. Starting the cube 0.28 - 0.08
# m forward gives MuJoCo 3.x the depth that 2.x reports (tests/test_envs.py, docs/contacts.md).
PUSHER_CUBE_SHIFT = 0.2


def floor_xml(template: Template, whole_terrain: bool = False) -> str:
    """The floor plane and the terrain boxes: the ``TERRAIN_WINDOW`` boxes placed around x = 0 (the model MJX
    batches and the env moves), or with ``whole_terrain`` every box of the course, static (for a viewer or
    another engine)."""
    ph = template.physics
    world = template.world
    if world == "swimmer":  # nothing collides with the swimmer's floor (conaffinity 0)
        return (
            f'    <geom name="floor" type="plane" pos="0 0 {ph.floor_z:g}" size="40 40 0.1" '
            'conaffinity="0" condim="3" material="grid"/>'
        )
    fr = "" if ph.floor_friction is None else f' friction="{" ".join(f"{v:g}" for v in ph.floor_friction)}"'
    parts = []
    if world != "gap":  # the gap course has no plane: off the terrain the robot falls
        parts.append(
            f'    <geom name="floor" type="plane" pos="0 0 0" size="200 200 0.125" conaffinity="1" '
            f'condim="3" margin="{WORLD_MARGIN:g}"{fr} material="grid"/>'
        )
    if world in TERRAIN_WINDOW:
        if whole_terrain:
            pos, quat, size = _box_geoms(np, terrain_boxes(world), terrain_profile(world)[2])
        else:
            pos, quat, size = terrain_window(np, world, 0.0)
        for k in range(len(pos)):
            parts.append(
                f'    <geom name="terrain{k}" type="box" pos="{_f(pos[k])}" quat="{_f(quat[k])}" '
                f'size="{_f(size[k])}" conaffinity="1" condim="3" margin="{WORLD_MARGIN:g}"{fr} '
                'rgba="0.45 0.45 0.5 1"/>'
            )
    return "\n".join(parts)


def extra_bodies_xml(template: Template) -> str:
    if template.world != "pusher":
        return ""
    # docs/environments.md, the Pusher: 2 m, 8 kg, frictionless box on x/y slides; frame origin at floor level
    x = 1.2 + PUSHER_CUBE_SHIFT
    return (
        '    <body name="cube" pos="0 0 0">\n'
        '      <joint name="cube_slide" type="slide" axis="1 0 0" limited="true" range="0 200" damping="5"/>\n'
        '      <joint name="cube_slide2" type="slide" axis="0 1 0" limited="true" range="-100 100" damping="5"/>\n'
        f'      <geom name="cube_geom" type="box" pos="{x:.17g} 0 1.02" size="1 1 1" density="1" friction="0 0 0" '
        f'contype="1" conaffinity="1" condim="3" margin="{WORLD_MARGIN:g}" rgba="0.3 0.5 0.9 1"/>\n'
        "    </body>"
    )


def contact_excludes_xml(template: Template) -> str:
    if template.world != "pusher":
        return ""
    # the cube hovers 2 cm above the floor, beyond the pair margin: the pair never makes contact
    return '  <contact>\n    <exclude body1="world" body2="cube"/>\n  </contact>'


def _f(x) -> str:
    return " ".join(f"{float(v):.17g}" for v in np.atleast_1d(x))
