"""The MuJoCo 2 reference fixture of every task, and the engine comparison behind docs/contacts.md.

Each task's initial body (no reset noise, no design edits), exported with ``to_mjcf`` (the whole terrain course
as static boxes), is driven by one fixed open-loop control (``fixed_control``) for up to ``HORIZON`` control steps
in MuJoCo 2.3.3 (midphase disabled and its default solver settings, as in the reference XMLs under the paper's
MuJoCo 2.1), in a separate process (``tools/mujoco2_runner.py``); the states it returns are scored by the env's
own reward and termination formulas (``CPUEnv.score``). Written once; ``tests/test_envs.py`` only
reads the numbers.

    pip install --target /tmp/mujoco2 mujoco==2.3.3
    python tools/contact_reference.py --mujoco2 /tmp/mujoco2              # writes tests/data/mujoco2_reference.json
    python tools/contact_reference.py --mujoco2 /tmp/mujoco2 --compare    # + runs/contact_reference.*

``--compare`` also runs the project's engines on the same bodies and controls (CPU MuJoCo 3.17, MJX in float64
and float32 with the tasks' RK4 physics, and MJX float32 with the ``fast`` preset's Euler / 4 iterations) and
reports, per task, the largest reward error over the first 0.4 s of simulated time (relative to the reference's
largest reward there) and the termination step.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)

import jax  # noqa: E402

import envs_mjx  # noqa: E402
import morphologies as M  # noqa: E402
import sppo_jax  # noqa: E402
from envs_mjx.cpu import CPUEnv  # noqa: E402
from morphologies import worlds  # noqa: E402

HORIZON = 150  # control steps at most; a reference episode that terminates earlier stops there
WINDOW_S = 0.4  # simulated seconds over which rewards are compared (long horizons diverge chaotically)
CONTROL = {"amplitude": 0.6, "period": 25.0, "phase": 1.3}  # fixed_control's parameters, kept in the fixture
FIXTURE = os.path.join(ROOT, "tests", "data", "mujoco2_reference.json")
FAST = {"integrator": "Euler", "solver_iterations": 4, "ls_iterations": 4}  # the `fast` preset's physics


def fixed_control(steps: int, num_nodes: int, amplitude: float, period: float, phase: float) -> np.ndarray:
    """[steps, num_nodes]: node i at control step k (0-based) gets amplitude * sin(2 pi (k + 1) / period + phase i)
    (the root's entry is unused)."""
    k = np.arange(1, steps + 1)[:, None]
    i = np.arange(num_nodes)[None, :]
    return amplitude * np.sin(2 * np.pi * k / period + phase * i)


def execution_start(task: str):
    """(env, CPU env at its execution start, concrete qpos, qvel) of the task's initial body without noise."""
    env = envs_mjx.make(task, reset_noise=0.0)
    cpu = CPUEnv(env, seed=0)
    cpu.start_initial_body()
    return env, cpu, cpu.data.qpos.copy(), cpu.data.qvel.copy()


def concrete_control(cpu: CPUEnv, control: np.ndarray) -> np.ndarray:
    """[K, nu]: the padded per-node control in the concrete model's actuator order."""
    out = np.zeros((control.shape[0], cpu.model.nu))
    for i in np.flatnonzero(np.asarray(cpu.morph.exists))[1:]:
        out[:, cpu.body.actuator[i]] = control[:, i]
    return out


def score(cpu: CPUEnv, qpos: np.ndarray, qvel: np.ndarray, control: np.ndarray, q0: np.ndarray):
    """Per-step rewards up to and including the first termination, and its step (1-based, None: none)."""
    prev = cpu.map.to_padded(q0, np.zeros_like(qvel[0]))[0]
    rewards = []
    for k in range(len(qpos)):
        qp1, qv1 = cpu.map.to_padded(qpos[k], qvel[k])
        r, term, _ = cpu.score(prev, qp1, qv1, control[k], k + 1)
        rewards.append(r)
        if term:
            return rewards, k + 1
        prev = qp1
    return rewards, None


def mujoco2_states(cases: dict, site: str) -> tuple:
    """Run ``tools/mujoco2_runner.py`` on ``cases`` (name -> dict of arrays) with ``site`` first on the path."""
    with tempfile.TemporaryDirectory() as tmp:
        src, dst = os.path.join(tmp, "in.npz"), os.path.join(tmp, "out.npz")
        np.savez(src, **{f"{c}/{k}": v for c, d in cases.items() for k, v in d.items()})
        env = {**os.environ, "PYTHONPATH": site}
        subprocess.run([sys.executable, os.path.join(HERE, "mujoco2_runner.py"), src, dst], check=True, env=env)
        out = np.load(dst)
        return str(out["version"]), {c: (out[f"{c}/qpos"], out[f"{c}/qvel"]) for c in cases}


def make_fixture(site: str, tasks) -> dict:
    cases, starts = {}, {}
    for task in tasks:
        env, cpu, q0, v0 = execution_start(task)
        control = fixed_control(HORIZON, env.num_nodes, **CONTROL)
        xml = M.to_mjcf(env.template, cpu.morph, whole_terrain=True)
        cases[task] = {
            "xml": np.asarray(xml),
            "qpos": q0,
            "qvel": v0,
            "ctrl": concrete_control(cpu, control),
            "frame_skip": np.asarray(env.frame_skip),
        }
        starts[task] = (env, cpu, q0, control)
        print(f"[{task}] exported: {int(np.asarray(cpu.morph.exists).sum())} bodies", flush=True)
    version, states = mujoco2_states(cases, site)
    out = {"mujoco": version, "horizon": HORIZON, "window_s": WINDOW_S, "control": CONTROL, "tasks": {}}
    for task in tasks:
        env, cpu, q0, control = starts[task]
        rewards, end = score(cpu, *states[task], control, q0)
        out["tasks"][task] = {"dt": env.dt, "rewards": rewards, "terminated_at": end}
        print(f"[{task}] MuJoCo {version}: {len(rewards)} steps, terminated at {end}", flush=True)
    return out


def gap_heightfield(xml: str):
    """TerrainCrosser's exported MJCF with the box course replaced by gap.xml's two heightfield geoms ("floor1"
    at (17, 0, -1.5), "floor2" at (81, 0, -1.5), size 32 32 2 0.1, 496 x 369 samples of gap_terrain.png's red
    channel / 246; docs/environments.md, terrains), and that heightfield's data."""
    lines = [ln for ln in xml.splitlines() if 'name="terrain' not in ln]
    cols = worlds._gap_columns() / 246.0
    rows = 369
    asset = f'    <hfield name="floor" nrow="{rows}" ncol="{len(cols)}" size="32 32 2 0.1"/>'
    geoms = [
        f'    <geom name="floor{i}" type="hfield" hfield="floor" pos="{x} 0 -1.5" conaffinity="1" condim="3" '
        f'margin="{worlds.WORLD_MARGIN:g}"/>'
        for i, x in ((1, 17), (2, 81))
    ]
    out = []
    for ln in lines:
        out.append(ln)
        if ln.strip() == "<asset>":
            out.append(asset)
        if ln.strip() == "<worldbody>":
            out.extend(geoms)
    return "\n".join(out), np.tile(cols, (rows, 1))


def terrain_check(site: str, steps: int = 300) -> dict:
    """TerrainCrosser in MuJoCo 2.3.3 on the project's boxes vs on the reference's heightfield, zero and fixed
    control for ``steps`` control steps: the returns, the largest reward difference and the termination steps."""
    env, cpu, q0, v0 = execution_start("terraincrosser")
    xml = M.to_mjcf(env.template, cpu.morph, whole_terrain=True)
    hxml, hdata = gap_heightfield(xml)
    controls = {"zero": np.zeros((steps, env.num_nodes)), "fixed": fixed_control(steps, env.num_nodes, **CONTROL)}
    cases = {}
    for name, c in controls.items():
        base = {"qpos": q0, "qvel": v0, "ctrl": concrete_control(cpu, c), "frame_skip": np.asarray(env.frame_skip)}
        cases[f"boxes-{name}"] = {**base, "xml": np.asarray(xml)}
        cases[f"hfield-{name}"] = {**base, "xml": np.asarray(hxml), "hfield": hdata}
    _, states = mujoco2_states(cases, site)
    out = {}
    for name, c in controls.items():
        (rb, eb), (rh, eh) = (score(cpu, *states[f"{w}-{name}"], c, q0) for w in ("boxes", "hfield"))
        m = min(len(rb), len(rh))
        out[name] = {
            "steps": steps,
            "boxes_return": float(np.sum(rb)),
            "hfield_return": float(np.sum(rh)),
            "boxes_end": eb,
            "hfield_end": eh,
            "max_reward_diff": float(np.max(np.abs(np.subtract(rb[:m], rh[:m])))),
        }
        print(f"[terraincrosser, {name} control] MuJoCo 2.3.3 boxes vs heightfield: {out[name]}", flush=True)
    return out


def mjx_open_loop(env, control, key):
    """(rewards [K], terminated [K]) of the MJX env's initial body (zero design actions) under ``control`` [K, N];
    after a termination the env's auto-reset episode is in its design stage. One env step in one scan body, so
    the step compiles once."""
    design = env.config.num_skeleton_steps + 1
    za = env.zero_action()
    control = jax.numpy.asarray(control, za.control.dtype)
    steps = jax.numpy.concatenate([jax.numpy.zeros((design,) + control.shape[1:], control.dtype), control])

    def body(st, c):
        st = env.step(st, za.replace(control=c))
        return st, (st.reward, st.terminated)

    reward, terminated = jax.lax.scan(body, env.reset(key), steps)[1]
    return reward[design:], terminated[design:]


def project_engines(task: str, steps: int) -> dict:
    """Rewards and termination step of the project's engines on the fixture's body and control."""
    env, cpu, _, _ = execution_start(task)
    control = fixed_control(steps, env.num_nodes, **CONTROL)
    res = {}
    rewards, end = [], None
    for k in range(steps):
        _, r, term, _, _ = cpu.step(control=control[k])
        rewards.append(r)
        if term:
            end = k + 1
            break
    res["cpu-3.17"] = (rewards, end)
    for name, physics, x64 in (("mjx-f64", None, True), ("mjx-f32", None, False), ("mjx-f32-fast", FAST, False)):
        with jax.enable_x64(x64):
            e = envs_mjx.make(task, reset_noise=0.0, **({"physics": physics} if physics else {}))
            r, t = jax.jit(lambda c, k: mjx_open_loop(e, c, k))(control, jax.random.PRNGKey(0))
            r, t = np.asarray(r, np.float64), np.asarray(t)
        end = int(np.argmax(t)) + 1 if t.any() else None
        res[name] = (list(r[:end] if end else r), end)
    return res


def compare(fixture: dict) -> dict:
    rows = {}
    for task, ref in fixture["tasks"].items():
        window = int(round(WINDOW_S / ref["dt"]))
        r_ref = np.asarray(ref["rewards"])
        scale = max(np.max(np.abs(r_ref[:window])), 1e-9)
        rows[task] = {"window_steps": window, "reward_scale": scale, "reference_end": ref["terminated_at"]}
        for name, (rewards, end) in project_engines(task, len(r_ref)).items():
            m = min(window, len(rewards), len(r_ref))
            err = np.abs(np.asarray(rewards[:m]) - r_ref[:m])
            rows[task][name] = {
                "max_rel_error": float(err.max() / scale),
                "mean_rel_error": float(err.mean() / scale),
                "end": end,
            }
        print(
            f"[{task}] "
            + ", ".join(
                f"{k} {v['max_rel_error']:.1e} (end {v['end']})" for k, v in rows[task].items() if isinstance(v, dict)
            )
            + f"; reference end {ref['terminated_at']}",
            flush=True,
        )
    return rows


def write_comparison(rows: dict, terrain: dict, version: str, path: str) -> None:
    with open(path + ".json", "w") as f:
        json.dump({"mujoco_reference": version, "tasks": rows, "terraincrosser_heightfield": terrain}, f, indent=1)
    engines = ("cpu-3.17", "mjx-f64", "mjx-f32", "mjx-f32-fast")
    lines = [
        f"# The project's engines against MuJoCo {version} (`tools/contact_reference.py --compare`)",
        "",
        f"Initial bodies, fixed open-loop control, up to {HORIZON} control steps. Reward error: the largest "
        f"|reward - reference| over the first {WINDOW_S} s, relative to the reference's largest |reward| there. "
        "End: the control step at which the episode terminated (- : not within the horizon).",
        "",
        "| task | " + " | ".join(f"{e} error | {e} end" for e in engines) + " | reference end |",
        "|---|" + "---|---|" * len(engines) + "---|",
    ]
    for task, r in rows.items():
        cells = [f"{r[e]['max_rel_error'] * 100:.3g}% | {r[e]['end'] or '-'}" for e in engines]
        lines.append(f"| {task} | " + " | ".join(cells) + f" | {r['reference_end'] or '-'} |")
    lines += [
        "",
        f"TerrainCrosser in MuJoCo {version}, the project's box course against the reference's heightfield "
        f"(gap.xml's two hfield geoms), {next(iter(terrain.values()))['steps']} control steps:",
        "",
        "| control | return, boxes | return, heightfield | largest reward difference | end, boxes | end, heightfield |",
        "|---|---|---|---|---|---|",
    ]
    for name, t in terrain.items():
        lines.append(
            f"| {name} | {t['boxes_return']:.2f} | {t['hfield_return']:.2f} | {t['max_reward_diff']:.3f} | "
            f"{t['boxes_end'] or '-'} | {t['hfield_end'] or '-'} |"
        )
    with open(path + ".md", "w") as f:
        f.write("\n".join(lines) + "\n")


def main(argv=None):
    sppo_jax.configure()
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--mujoco2", required=True, help="a folder holding mujoco==2.3.3 (pip install --target DIR)")
    p.add_argument("--tasks", default=",".join(envs_mjx.names()), help="comma-separated (default: all)")
    p.add_argument("--out", default=FIXTURE)
    p.add_argument("--compare", action="store_true", help="also compare the project's engines with it")
    p.add_argument(
        "--results",
        default=os.path.join("runs", "contact_reference"),
        help="<results>.json|md of --compare (experiments/results/contact_reference is the curated copy)",
    )
    a = p.parse_args(argv)
    jax.config.update("jax_enable_x64", True)  # float64 bodies, as the tests build them (the designs' theta)
    fixture = make_fixture(a.mujoco2, a.tasks.split(","))
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(fixture, f, indent=1)
    if a.compare:
        os.makedirs(os.path.dirname(os.path.abspath(a.results)), exist_ok=True)
        write_comparison(compare(fixture), terrain_check(a.mujoco2), fixture["mujoco"], a.results)


if __name__ == "__main__":
    main()
