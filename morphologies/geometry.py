"""Body geometry from the design parameters (docs/environments.md, design space) and MuJoCo's geom mass/inertia rules.

Every function takes the array module ``xp`` (numpy for the exact host-side MJCF, jax.numpy inside jit), so
the MJCF export and the in-JAX model fields come from the same formulas.
"""

from __future__ import annotations

import numpy as np

from morphologies.template import EXT, GEAR, SIZE, Template


def geometry(xp, template: Template, params) -> dict:
    """Local-coordinate geometry of every node from its physical parameters ``params`` [N, 5].

    Returns (all in the node's body frame, which is translated, never rotated, from its parent's):
      body_pos [N, 3]: the body origin in the parent frame (the parent's bone end; the root: its XML position);
      offset [N, 3]: bone_end - bone_start (exactly-zero offsets get 1e-8 on x, as the reference does);
      cap_from / cap_to [N, 3]: capsule end points (-ext_start along the bone, to the bone end);
      radius [N]: capsule radius (the ant root: its fixed sphere radius); gear [N].
    """
    n = template.num_nodes
    a0, a1 = template.offset_axes
    zeros = xp.zeros((n,), params.dtype)
    cols = [zeros, zeros, zeros]
    cols[a0] = params[:, 0]
    cols[a1] = params[:, 1]
    offset = xp.stack(cols, axis=1)
    exact_zero = xp.all(offset == 0.0, axis=1)
    offset = offset + xp.stack([xp.where(exact_zero, 1e-8, 0.0), zeros, zeros], axis=1)

    # Where children attach: the bone end, except for a no_root_offset root (children start at its origin).
    attach = offset
    if template.no_root_offset:
        attach = xp.concatenate([xp.zeros((1, 3), params.dtype), offset[1:]], axis=0)
    parent = np.maximum(template.parent, 0)
    root_pos = xp.asarray(np.asarray(template.body.root_pos)[None, :], params.dtype)
    body_pos = xp.where(xp.asarray(template.parent >= 0)[:, None], attach[parent], root_pos)

    length = xp.sqrt(xp.sum(offset**2, axis=1))
    direction = offset / length[:, None]
    ext = params[:, EXT]
    radius = params[:, SIZE]
    if template.body.kind == "ant":  # the sphere root keeps its XML radius (never designable)
        radius = xp.concatenate([xp.full((1,), template.body.root_size, params.dtype), radius[1:]])
        ext = xp.concatenate([xp.zeros((1,), params.dtype), ext[1:]])
    return dict(
        body_pos=body_pos,
        offset=offset,
        cap_from=-ext[:, None] * direction,
        cap_to=offset,
        radius=radius,
        gear=params[:, GEAR],
    )


def z2quat(xp, vec):
    """MuJoCo's mjuu_z2quat: minimal rotation taking +z to ``vec`` [..., 3] (anti-parallel: 180 deg about x)."""
    z = xp.broadcast_to(xp.asarray([0.0, 0.0, 1.0], vec.dtype), vec.shape)
    axis = xp.cross(z, vec)
    s = xp.sqrt(xp.sum(axis**2, axis=-1))
    degenerate = s < 1e-10
    safe = xp.where(degenerate, 1.0, s)
    axis = xp.where(degenerate[..., None], xp.asarray([1.0, 0.0, 0.0], vec.dtype), axis / safe[..., None])
    ang = xp.arctan2(s, vec[..., 2])
    return xp.concatenate([xp.cos(ang / 2)[..., None], axis * xp.sin(ang / 2)[..., None]], axis=-1)


def capsule_frame(xp, cap_from, cap_to):
    """Capsule ``fromto`` -> (pos, quat, half_length), as MuJoCo's compiler does (its frame's z axis points
    from ``to`` towards ``from``)."""
    axis = cap_from - cap_to
    half = 0.5 * xp.sqrt(xp.sum(axis**2, axis=-1))
    return 0.5 * (cap_from + cap_to), z2quat(xp, axis), half


def capsule_mass_inertia(xp, density, radius, half_length):
    """Mass and principal inertia (about the capsule's own frame, z = axis) of a solid capsule.

    A cylinder of height h = 2*half_length plus two hemispheres (MuJoCo's compile rule, docs/physics.md).
    """
    h = 2.0 * half_length
    r = radius
    m_cyl = density * np.pi * r**2 * h
    m_sph = density * 4.0 / 3.0 * np.pi * r**3
    i_xx = m_cyl * (3.0 * r**2 + h**2) / 12.0 + m_sph * (0.4 * r**2 + h**2 / 4.0 + 3.0 * h * r / 8.0)
    i_zz = m_cyl * r**2 / 2.0 + m_sph * 0.4 * r**2
    return m_cyl + m_sph, xp.stack([i_xx, i_xx, i_zz], axis=-1)


def sphere_mass_inertia(density, radius):
    m = density * 4.0 / 3.0 * np.pi * radius**3
    return m, 0.4 * m * radius**2
