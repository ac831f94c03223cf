"""The MuJoCo 2.3.3 fixture of tests/data/mujoco2_reference.json, written once by tools/contact_reference.py: the
initial body of every task under a fixed open-loop control in the paper's engine family, per task the per-step
rewards and the termination step (docs/contacts.md)."""

import json
import os

import numpy as np

with open(os.path.join(os.path.dirname(__file__), "data", "mujoco2_reference.json")) as _f:
    MUJOCO2 = json.load(_f)


def fixture_control(steps, num_nodes):
    """The fixture's control (tools/contact_reference.py: fixed_control): amplitude sin(2 pi (k + 1) / period +
    phase i) for node i at control step k."""
    c = MUJOCO2["control"]
    k = np.arange(1, steps + 1)[:, None]
    return c["amplitude"] * np.sin(2 * np.pi * k / c["period"] + c["phase"] * np.arange(num_nodes)[None, :])
