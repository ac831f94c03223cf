"""Step exported bodies in another MuJoCo (2.x) under a fixed control: the physics half of the reference fixture.

Run by ``tools/contact_reference.py`` in a separate process whose ``sys.path`` starts with a folder holding
``mujoco==2.3.3`` (``pip install --target DIR mujoco==2.3.3``); it imports only numpy and that mujoco, never the
project (whose packages import MuJoCo 3 and MJX).

    python tools/mujoco2_runner.py IN.npz OUT.npz

IN holds, per case ``c``: ``c/xml`` (MJCF text), ``c/qpos``, ``c/qvel`` (the execution start), ``c/ctrl``
[K, nu] (one row per control step), ``c/frame_skip`` and optionally ``c/hfield`` (the heightfield data, values
in [0, 1], of a model that declares one: MuJoCo reads it from a PNG otherwise). OUT holds ``c/qpos`` [K, nq] and
``c/qvel`` [K, nv]: the state after each control step. Solver settings are the reference XMLs' (none set:
MuJoCo 2's defaults, 100 iterations, tolerance 1e-8) and the midphase is disabled, as in the paper's MuJoCo
2.1.0, which had none.
"""

import re
import sys

import mujoco
import numpy as np


def load(xml: str):
    """The model of an MJCF string written for MuJoCo 3, with what MuJoCo 2 does not parse or the reference does
    not set taken out: the line-search iterations (a MuJoCo 3 option) and the solver iterations."""
    xml = re.sub(r'\s(ls_)?iterations="[^"]*"', "", xml)
    model = mujoco.MjModel.from_xml_string(xml)
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_MIDPHASE)
    return model


def run(xml, qpos, qvel, ctrl, frame_skip, hfield=None):
    model = load(xml)
    if hfield is not None:
        model.hfield_data[:] = np.ravel(hfield)
    data = mujoco.MjData(model)
    data.qpos[:], data.qvel[:] = qpos, qvel
    mujoco.mj_forward(model, data)
    qs, vs = [], []
    for row in ctrl:
        data.ctrl[:] = row
        for _ in range(int(frame_skip)):
            mujoco.mj_step(model, data)
        qs.append(data.qpos.copy())
        vs.append(data.qvel.copy())
    return np.asarray(qs), np.asarray(vs)


def main(src, dst):
    inp = np.load(src)
    cases = sorted({k.split("/")[0] for k in inp.files})
    out = {"version": np.asarray(mujoco.__version__)}
    for c in cases:
        hfield = inp[f"{c}/hfield"] if f"{c}/hfield" in inp.files else None
        q, v = run(
            str(inp[f"{c}/xml"]), inp[f"{c}/qpos"], inp[f"{c}/qvel"], inp[f"{c}/ctrl"], inp[f"{c}/frame_skip"], hfield
        )
        out[f"{c}/qpos"], out[f"{c}/qvel"] = q, v
    np.savez(dst, **out)


if __name__ == "__main__":
    main(*sys.argv[1:3])
