"""A device-free cost model of the learning phase: kernels, memory bytes and matmul FLOPs read from the optimized HLO.

The learning phase of one update is bandwidth-bound on a GPU (docs/performance.md): its time is close to the bytes
its kernels read and write divided by the memory bandwidth. Those bytes can be counted without a GPU, from the
optimized HLO that XLA compiles on any backend (here the CPU): every top-level instruction of a computation is one
kernel (a fusion, a matmul, a copy, ...), which reads its operands and writes its output once, and every loop body
runs as often as its trip count. So a developer without a GPU sees what a change does to the bytes of an update.

What is counted (`hlo_cost`):
- a kernel's bytes are its output's plus its operands' sizes, except that an operand only sliced or gathered from
  counts the slices' sizes, and an in-place `dynamic-update-slice` counts the update written, not the buffer;
- parameters, constants, tuples, get-tuple-element and bitcasts are free; `while`, `conditional` and `call` are
  control flow, costing their computations;
- a `while` runs its body ``known_trip_count`` times (XLA annotates scans with it); a loop whose trip count is data
  dependent (the CG solve) runs the count its scope is given in ``trip_counts`` (e.g. ``{"cg": 9.0}``), else once,
  and is listed under ``unknown_trip_counts``;
- a `conditional` costs one branch. Where its branches are buckets (named scopes ``episodes{c}``, leader minibatch
  episodes, and ``nodes{k}``, tokens per state, `sppo_jax.compact`) and the skip: per run of the ``episodes`` plan
  (the valid episodes of each leader minibatch of an epoch; None: every one full), the skip for 0 episodes, else
  the smallest c holding them and the smallest k >= ``real_nodes`` (the minibatches' mean real nodes per state;
  None: the largest); other conditionals cost their most expensive branch (every minibatch runs; none is
  skipped), except in a scope given a share in ``branch_weights``, which mixes its dearest and cheapest branches;
- a fused kernel (`sppo_jax.fused`, named scope ``fused_kernel``; on the CPU Pallas' interpret mode lowers it to
  a loop over its programs, after filling its output buffers and copying its arguments) is one kernel that reads
  its inputs and writes its outputs once (the loop's state), its intermediates staying on chip as on a GPU;
- FLOPs are those of matmuls (2 x output elements x contracted size), which dominate these networks.

The CPU's fusion decisions differ from a GPU's, so kernel counts are indicative; bytes track the GPU's within ~10%
on the crawler (docs/performance.md).
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections import defaultdict

_DTYPE_BYTES = {
    "pred": 1,
    "s4": 0.5,
    "u4": 0.5,
    "s8": 1,
    "u8": 1,
    "f8e4m3fn": 1,
    "f8e5m2": 1,
    "s16": 2,
    "u16": 2,
    "f16": 2,
    "bf16": 2,
    "s32": 4,
    "u32": 4,
    "f32": 4,
    "s64": 8,
    "u64": 8,
    "f64": 8,
    "c64": 8,
    "c128": 16,
}
_ARRAY = re.compile(r"\b(" + "|".join(_DTYPE_BYTES) + r")\[([0-9,]*)\]")
_FREE = {"parameter", "constant", "get-tuple-element", "tuple", "bitcast", "after-all", "opt-barrier", "copy-done"}
_SLICERS = {"slice", "dynamic-slice", "gather"}
_HEADER = re.compile(r"^(ENTRY )?%?([\w.\-]+) \(.*\) -> .* \{$")
_INSTR = re.compile(r"^\s*(ROOT )?%([\w.\-]+) = ")
_OP_NAME = re.compile(r'op_name="([^"]*)"')
_TRIP = re.compile(r'"known_trip_count":\{"n":"(\d+)"\}')
_FUSED_SCOPE = "fused_kernel"  # sppo_jax.fused.KERNEL_SCOPE
_BUCKET_AXES = ("episodes", "nodes")  # named scopes episodes{c} / nodes{k} of sppo_jax.updates' bucket steps


def in_scope(op_name: str, scope: str) -> bool:
    """Whether an op_name lies in the named scope ``scope``, also as transformed by autodiff or vmap
    (``.../transpose(jvp(scope))/...``)."""
    return re.search(rf"(?:^|[/(]){re.escape(scope)}(?:[/)]|$)", op_name) is not None


def _scope_tags(op_name: str) -> dict:
    """{axis: size} of the bucket scopes (``episodes{c}``, ``nodes{k}``) that an op_name lies in."""
    found = ((a, re.search(rf"(?:^|[/(]){a}(\d+)(?:[/)]|$)", op_name)) for a in _BUCKET_AXES)
    return {a: int(m.group(1)) for a, m in found if m}


def array_bytes(shape: str) -> float:
    """Bytes of every array in an HLO shape string (a tuple's elements summed): ``f32[64,32]{1,0}`` -> 8192."""
    return sum(_DTYPE_BYTES[t] * math.prod(int(d) for d in dims.split(",") if d) for t, dims in _ARRAY.findall(shape))


@dataclasses.dataclass
class Instr:
    name: str
    shape: str  # the output's HLO shape
    opcode: str
    operands: list  # names of the operand instructions
    args: str  # the operand list's text (a parameter's number, a constant's value)
    attrs: str  # everything after the operand list
    root: bool

    @property
    def op_name(self) -> str:
        m = _OP_NAME.search(self.attrs)
        return m.group(1) if m else ""

    def called(self, key: str) -> list:
        """The computations named by attribute ``key`` (``calls``, ``body``, ``branch_computations``, ...)."""
        m = re.search(rf"\b{key}=(\{{[^}}]*\}}|%?[\w.\-]+)", self.attrs)
        return [] if m is None else [s.strip().lstrip("%") for s in m.group(1).strip("{}").split(",") if s.strip()]


def _balanced(text: str, start: int) -> int:
    """Index just past the bracket group opening at ``text[start]``."""
    depth = 0
    for i in range(start, len(text)):
        depth += text[i] in "({["
        depth -= text[i] in ")}]"
        if depth == 0:
            return i + 1
    raise ValueError(f"unbalanced HLO text: {text[start : start + 80]!r}")


def _parse_instr(line: str) -> Instr | None:
    m = _INSTR.match(line)
    if m is None:
        return None
    rest = line[m.end() :]
    end = _balanced(rest, 0) if rest.startswith("(") else rest.index(" ")
    shape, rest = rest[:end], rest[end:].lstrip()
    opcode = rest[: rest.index("(")]
    close = _balanced(rest, len(opcode))
    args = rest[len(opcode) + 1 : close - 1]
    return Instr(m.group(2), shape, opcode, re.findall(r"%([\w.\-]+)", args), args, rest[close:], bool(m.group(1)))


def parse_hlo(text: str) -> tuple[dict, str]:
    """({computation name: [Instr]}, entry name) of an HLO module's text (`jax.stages.Compiled.as_text()`)."""
    comps, entry, current = {}, None, None
    for line in text.splitlines():
        h = _HEADER.match(line)
        if h:
            current = comps.setdefault(h.group(2), [])
            entry = h.group(2) if h.group(1) else entry
        elif line.startswith("}"):
            current = None
        elif current is not None and (ins := _parse_instr(line)) is not None:
            current.append(ins)
    if entry is None:
        raise ValueError("no ENTRY computation in the HLO text")
    return comps, entry


@dataclasses.dataclass
class Totals:
    kernels: float = 0.0
    bytes: float = 0.0
    flops: float = 0.0

    def add(self, other: "Totals", times: float = 1.0) -> None:
        self.kernels += other.kernels * times
        self.bytes += other.bytes * times
        self.flops += other.flops * times

    def as_dict(self) -> dict:
        return {"kernels": self.kernels, "bytes": self.bytes, "flops": self.flops}


class _Module:
    def __init__(self, text: str, trip_counts: dict, real_nodes: int | None, branch_weights: dict, episodes=None):
        self.comps, self.entry = parse_hlo(text)
        self.shapes = {c: {i.name: i.shape for i in instrs} for c, instrs in self.comps.items()}
        self.trip_counts, self.real_nodes, self.branch_weights = trip_counts, real_nodes, branch_weights
        self.episodes = None if episodes is None else list(episodes)
        self.unknown = {}
        self._own = {}
        self._inside_fused = False  # walking a fused kernel's body (its FLOPs)
        self._copies = {}  # computation -> the copies into its fused kernels' loops (`_loop_copies`)

    # --- one kernel
    def _dot_flops(self, comp: str, ins: Instr) -> float:
        lhs = _ARRAY.search(self.shapes[comp].get(ins.operands[0], ""))
        m = re.search(r"lhs_contracting_dims=\{([0-9,]*)\}", ins.attrs)
        if lhs is None or m is None:
            return 0.0
        dims = [int(d) for d in lhs.group(2).split(",") if d]
        contracted = math.prod(dims[int(i)] for i in m.group(1).split(",") if i)
        out = _ARRAY.search(ins.shape)
        return 2.0 * contracted * math.prod(int(d) for d in out.group(2).split(",") if d)

    def _flops_in(self, comp: str) -> float:
        total = 0.0
        for ins in self.comps.get(comp, []):
            if ins.opcode == "dot":
                total += self._dot_flops(comp, ins)
            elif ins.opcode == "fusion":  # a fusion nested in this one
                total += sum(self._flops_in(c) for c in ins.called("calls"))
        return total

    def _fusion_bytes(self, ins: Instr, comp: str) -> float:
        fused = self.comps[ins.called("calls")[0]]
        params = {int(f.args): f for f in fused if f.opcode == "parameter"}
        users = defaultdict(list)
        for f in fused:
            for o in f.operands:
                users[o].append(f)
        root = next(f for f in fused if f.root)
        outs = [root] if root.opcode != "tuple" else [next(f for f in fused if f.name == o) for o in root.operands]
        in_place = {o.operands[0] for o in outs if o.opcode == "dynamic-update-slice"}
        total = sum(
            2 * array_bytes(self.shapes[ins.called("calls")[0]][o.operands[1]])
            if o.opcode == "dynamic-update-slice"
            else array_bytes(o.shape)
            for o in outs
        )
        for i, name in enumerate(ins.operands):
            p = params.get(i)
            if p is None or p.name in in_place:
                continue
            us = users[p.name]
            if us and all(u.opcode in _SLICERS and u.operands[0] == p.name for u in us):
                total += min(sum(array_bytes(u.shape) for u in us), array_bytes(self.shapes[comp][name]))
            else:
                total += array_bytes(self.shapes[comp][name])
        return total

    def _kernel(self, comp: str, ins: Instr) -> Totals:
        if ins.opcode == "while" and in_scope(ins.op_name, _FUSED_SCOPE):  # a fused kernel's program loop
            inner, self._inside_fused = Totals(), True
            self.walk(ins.called("body")[0], self._trip_count(ins), lambda c, i, n, _: inner.add(self._kernel(c, i), n))
            self._inside_fused = False
            return Totals(1, array_bytes(ins.shape), inner.flops)
        if ins.opcode == "fusion":
            return Totals(1, self._fusion_bytes(ins, comp), self._flops_in(ins.called("calls")[0]))
        if ins.opcode in _SLICERS:
            return Totals(1, 2 * array_bytes(ins.shape))
        if ins.opcode == "dynamic-update-slice":
            return Totals(1, 2 * array_bytes(self.shapes[comp][ins.operands[1]]))
        operand_bytes = sum(array_bytes(self.shapes[comp].get(o, "")) for o in ins.operands)
        flops = self._dot_flops(comp, ins) if ins.opcode == "dot" else 0.0
        return Totals(1, array_bytes(ins.shape) + operand_bytes, flops)

    # --- control flow
    def _trip_count(self, ins: Instr) -> float:
        m = _TRIP.search(ins.attrs)
        if m:
            return float(m.group(1))
        for scope, n in self.trip_counts.items():
            if in_scope(ins.op_name, scope):
                return float(n)
        self.unknown[ins.op_name or ins.name] = 1.0
        return 1.0

    def _branches(self, ins: Instr) -> list:
        """[(branch computation, share of the runs)] of a conditional (rules: module docstring)."""
        branches = ins.called("branch_computations") or ins.called("true_computation") + ins.called("false_computation")
        tags = {b: self._tags(b) for b in branches}
        inside = _scope_tags(ins.op_name)  # a conditional within a bucket is no switch over that bucket's axis
        axes = [a for a in _BUCKET_AXES if a not in inside and len({t.get(a) for t in tags.values()}) > 1]
        if axes:  # a switch over buckets (and the skip): a bucket per run of the episode plan
            plan = self.episodes if "episodes" in axes and self.episodes is not None else [None]
            shares = defaultdict(float)
            for e in plan:
                shares[self._bucket_branch(tags, axes, e)] += 1.0 / len(plan)
            return list(shares.items())
        by_cost = sorted(branches, key=lambda b: self.cost(b).bytes)
        w = next((w for s, w in self.branch_weights.items() if in_scope(ins.op_name, s)), None)
        if w is None or len(by_cost) == 1:
            return [(by_cost[-1], 1.0)]
        return [(by_cost[-1], w), (by_cost[0], 1.0 - w)]

    def _bucket_branch(self, tags: dict, axes: list, episodes: int | None) -> str:
        """The branch of a bucket switch that a minibatch of ``episodes`` valid episodes (None: a full one; 0: the
        skip) and `real_nodes` real nodes per state (None: every slot) takes: along each axis the smallest bucket
        holding them (the largest where none does), then the dearest of what is left."""
        cands = [b for b, t in tags.items() if t]
        if episodes == 0 or not cands:
            return min((b for b, t in tags.items() if not t), key=lambda b: self.cost(b).bytes)
        for axis, target in (("episodes", episodes), ("nodes", self.real_nodes)):
            vals = {tags[b][axis] for b in cands if axis in tags[b]}
            if axis not in axes or not vals:
                continue
            v = max(vals) if target is None else min([x for x in vals if x >= target] or [max(vals)])
            cands = [b for b in cands if tags[b].get(axis) == v]
        return max(cands, key=lambda b: self.cost(b).bytes)

    def _tags(self, comp: str) -> dict:
        """{axis: size} of the buckets whose named scopes (``episodes{c}``, ``nodes{k}``) a branch's kernels carry."""
        tags = {}
        for ins in self.comps.get(comp, []):
            tags = {**_scope_tags(ins.op_name), **tags}
            if len(tags) == len(_BUCKET_AXES):
                break
        return tags

    def walk(self, comp: str, times: float, visit, trips: float = 1.0) -> None:
        """Call ``visit(comp, instr, executions, trips)`` for every kernel reachable from ``comp``, run ``times``
        times; ``trips`` counts the loop iterations alone (a branch's share of the runs left out)."""
        copies = self._loop_copies(comp)
        for ins in self.comps[comp]:
            if ins.opcode in _FREE or ins.name in copies:
                continue
            if not self._inside_fused and in_scope(ins.op_name, _FUSED_SCOPE):  # the rest fills output buffers
                if ins.opcode == "while":
                    visit(comp, ins, times, trips)
            elif ins.opcode == "while":
                n = self._trip_count(ins)
                self.walk(ins.called("body")[0], times * n, visit, trips * n)
                self.walk(ins.called("condition")[0], times * (n + 1), visit, trips * (n + 1))
            elif ins.opcode == "conditional":
                for branch, share in self._branches(ins):
                    self.walk(branch, times * share, visit, trips)
            elif ins.opcode == "call":
                self.walk(ins.called("to_apply")[0], times, visit, trips)
            else:
                visit(comp, ins, times, trips)

    def _loop_copies(self, comp: str) -> set:
        """The copies that XLA puts in front of a fused kernel's program loop (its state may not alias the
        arguments): interpret mode's, as the loop is; a GPU kernel reads its arguments in place."""
        if comp not in self._copies:
            by_name = {i.name: i for i in self.comps[comp]}
            states = [
                by_name.get(i.operands[0])
                for i in self.comps[comp]
                if i.opcode == "while" and i.operands and in_scope(i.op_name, _FUSED_SCOPE)
            ]
            ops = [by_name.get(o) for t in states if t is not None and t.opcode == "tuple" for o in t.operands]
            self._copies[comp] = {o.name for o in ops if o is not None and o.opcode == "copy"}
        return self._copies[comp]

    def cost(self, comp: str) -> Totals:
        if comp not in self._own:
            t = Totals()
            self.walk(comp, 1.0, lambda c, ins, n, _: t.add(self._kernel(c, ins), n))
            self._own[comp] = t
        return self._own[comp]


def hlo_cost(
    text: str, scopes=(), trip_counts=None, real_nodes: int | None = None, branch_weights=None, episodes=None
) -> dict:
    """Kernels, bytes and matmul FLOPs of one run of a compiled module (rules: module docstring).

    ``scopes``: named scopes (`jax.named_scope`) to report on their own: for each, the totals of the kernels whose
    op_name holds it, and ``runs``, the most frequent loop trip count among them (a loop body's runs per update;
    ``per_run`` = totals / runs, a mean over the branches it takes). ``trip_counts``: {scope: iterations} of
    data-dependent loops. ``branch_weights``: {scope: share of runs}: a conditional in that scope costs its dearest
    branch in that share of its runs and its cheapest in the others (e.g. the minibatches that hold design
    states). ``episodes``: the valid episodes of each leader minibatch of an epoch (None: all full). Returns
    {"total": {kernels, bytes, flops}, "scopes": {scope: {runs, total, per_run}}, "unknown_trip_counts": [op_name]}.
    """
    mod = _Module(text, dict(trip_counts or {}), real_nodes, dict(branch_weights or {}), episodes)
    total = Totals()
    by_scope = {s: Totals() for s in scopes}
    runs = {s: defaultdict(float) for s in scopes}

    def visit(comp, ins, n, trips):
        k = mod._kernel(comp, ins)
        total.add(k, n)
        for s in scopes:
            if in_scope(ins.op_name, s):
                by_scope[s].add(k, n)
                runs[s][trips] += 1

    mod.walk(mod.entry, 1.0, visit)
    out = {"total": total.as_dict(), "scopes": {}, "unknown_trip_counts": sorted(mod.unknown)}
    for s in scopes:
        r = max(runs[s], key=runs[s].get) if runs[s] else 0.0
        t = by_scope[s].as_dict()
        out["scopes"][s] = {"runs": r, "total": t, "per_run": {k: v / r for k, v in t.items()} if r else t}
    return out


# ---------------------------------------------------------------------------------------------- the learning phase

LOOP_SCOPES = ("leader_minibatch", "follower_minibatch", "bodygen_minibatch", "cg")  # named in sppo_jax.updates
DESIGN_SCOPE = "design_states"  # sppo_jax.updates: BodyGen's branch for minibatches holding design states


def design_minibatch_share(trainer, episodes: int | None = None) -> float:
    """The share of BodyGen's minibatches that hold design states when the leader batch holds ``episodes`` (None:
    it is full): its design transitions come first in every epoch (docs/algorithm.md, the BodyGen baseline), so they
    fill ceil(episodes x design steps / minibatch) of the epoch's minibatches."""
    cfg = trainer.config
    design = (trainer.leader_capacity if episodes is None else episodes) * trainer.num_design
    slots = design + cfg.num_envs * trainer.unroll_length
    mb = min(cfg.minibatch_size, slots)
    return min(1.0, math.ceil(design / mb) / max(1, slots // mb))


def learning_phase_hlo(trainer) -> str:
    """The optimized CPU HLO of ``trainer``'s learning phase: its `update_fn` on the follower and leader
    batches of one update, compiled from abstract shapes alone (nothing is simulated or run)."""
    import functools

    import jax

    from sppo_jax.train import update_keys

    state = jax.eval_shape(trainer.init, jax.random.PRNGKey(0))

    def batches(state):
        keys = update_keys(state.rng, state.update)
        carry, tr = trainer._collect(state, keys["reset"], keys["action"])
        return trainer.learner_batches(state, carry, tr, keys["planner"])[:2]

    fb, lb = jax.eval_shape(batches, state)
    params = (state.leader, state.follower, state.critic)
    key = jax.eval_shape(lambda: jax.random.key(0))
    update = functools.partial(trainer.update_fn, trainer.learner, num_skel=trainer.num_skel)
    with jax.default_device(jax.devices("cpu")[0]):  # the model is defined on the CPU's HLO, whatever the device
        return jax.jit(update).lower(params, state.opt, fb, lb, key).compile().as_text()


def _loops(c: dict) -> dict:
    """The loop bodies of an `hlo_cost` result, the leader minibatch also without its CG solve (``outside_cg``)."""
    loops = {s: v for s, v in c["scopes"].items() if v["runs"]}
    if "leader_minibatch" in loops and "cg" in loops:
        lead, cg = loops["leader_minibatch"], loops["cg"]
        outside = {k: lead["total"][k] - cg["total"][k] for k in lead["total"]}
        loops["leader_minibatch"] = {**lead, "outside_cg": {k: v / lead["runs"] for k, v in outside.items()}}
    return loops


def leader_plan(trainer, episodes: int | None) -> list | None:
    """The valid episodes of each leader minibatch of an epoch when the leader batch holds ``episodes`` (valid
    ones first, `sppo_jax.updates.sppo_update`): full minibatches, then the rest, then empty ones. None: None."""
    if episodes is None:
        return None
    per, cap = trainer.config.leader_episodes_per_minibatch, trainer.leader_capacity
    if not 0 <= episodes <= cap:
        from sppo_jax.config import ConfigError

        raise ConfigError(f"leader episodes must lie in [0, {cap}], the leader batch's capacity (got {episodes})")
    return [min(per, max(0, episodes - j * per)) for j in range(max(1, math.ceil(cap / per)))]


def bucket_tokens(config, num_nodes: int, real_nodes: int) -> int:
    """What the update's node-bucket switch measures on minibatches of states with ``real_nodes`` real nodes each:
    that mean, or with tiles (`updates.tiled`: the "tiles" token layout or fused kernels) the rows per state of
    their tiles (`compact.tiled_tokens_per_state`: 2 states of 13 per 32-row tile make 16)."""
    from sppo_jax.updates import tiled

    if not tiled(config):
        return real_nodes
    import jax.numpy as jnp

    from sppo_jax.compact import tiled_tokens_per_state

    states = jnp.broadcast_to(jnp.arange(num_nodes) < real_nodes, (config.minibatch_size, num_nodes))
    return int(tiled_tokens_per_state(states))


def learning_phase_cost(
    trainer,
    cg_iterations: float,
    real_nodes: int | None = None,
    bandwidth: float = 3.0e12,
    leader_episodes: int | None = None,
):
    """The cost model's numbers for ``trainer``'s learning phase (`hlo_cost` of `learning_phase_hlo`): per update
    and per loop body (follower / leader / BodyGen minibatch, one CG iteration; the leader minibatch without its
    CG solve). Assumed: ``cg_iterations`` per solve; every minibatch full (BodyGen: design states in
    `design_minibatch_share` of them); with node buckets, every minibatch's states have ``real_nodes`` real nodes
    on average (None: as many as the task has slots, the worst case; with tiles every state has that
    many, and the bucket is the one its tiles pick, `bucket_tokens`), and ``by_real_nodes`` gives the update's
    totals at each bucket; the leader batch holds ``leader_episodes`` valid episodes (None: its capacity), which
    fill its minibatches in order (`leader_plan`; with ``leader_episode_buckets`` a part-full one runs at the
    smallest bucket holding its episodes). ``predicted_s`` = bytes / ``bandwidth`` (bytes/s; 3.0e12 is what an
    H100's HBM3 sustains on these kernels, docs/performance.md)."""
    import time

    from sppo_jax.compact import bucket_sizes

    plan = leader_plan(trainer, leader_episodes)
    t0 = time.perf_counter()
    text = learning_phase_hlo(trainer)
    compile_s = time.perf_counter() - t0
    cfg, n = trainer.config, trainer.env.obs_spec.num_nodes
    share = design_minibatch_share(trainer, leader_episodes)

    def at(nodes):
        return hlo_cost(text, LOOP_SCOPES, {"cg": cg_iterations}, nodes, {DESIGN_SCOPE: share}, plan)

    tokens = bucket_tokens(cfg, n, real_nodes if real_nodes is not None else n)
    c = at(tokens)
    total = c["total"]
    return {
        "method": cfg.method,
        "bytes_per_update": total["bytes"],
        "flops_per_update": total["flops"],
        "kernels_per_update": total["kernels"],
        "predicted_s": total["bytes"] / bandwidth,
        "bandwidth": bandwidth,
        "loops": _loops(c),
        "by_real_nodes": {k: at(k)["total"] for k in bucket_sizes(cfg.node_buckets, n)},
        "assumptions": {
            "cg_iterations": cg_iterations,
            "real_nodes": real_nodes,
            "bucket_tokens": tokens,
            "every_minibatch_full": leader_episodes is None,
            "leader_episodes": leader_episodes,
            "leader_minibatch_episodes": plan,
            "bodygen_design_minibatch_share": share if cfg.method == "bodygen" else None,
            "unknown_trip_counts": c["unknown_trip_counts"],
        },
        "num_nodes": n,
        "node_buckets": cfg.node_buckets,
        "leader_episode_buckets": cfg.leader_episode_buckets,
        "minibatch_size": cfg.minibatch_size,
        "leader_capacity": trainer.leader_capacity,
        "compile_s": compile_s,
    }
