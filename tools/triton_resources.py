"""Shared memory, registers and spills of the fused block's Triton kernels (`sppo_jax/fused.py`) on a Hopper GPU,
measured on any machine without one.

Each kernel is lowered for CUDA by Pallas (as `jax.jit` does on a GPU), and its Triton module is compiled for
sm_90 by the `triton` package (`pip install triton`, not a dependency of the project) with every given number of
software-pipelining stages and warps; ptxas (bundled with it) reports registers and spills. A kernel whose shared
memory exceeds a block's limit fails to launch on the GPU ("Shared memory size limit exceeded"), so this is the
check to run before a kernel change goes to one. The Triton that jaxlib bundles is another build, so the GPU's
numbers differ slightly (the forward at 3 stages, before the FFN chunks: 412,672 bytes there, 415,744 here).

    python tools/triton_resources.py [--stages 1,3] [--warps 4,8] [--group 16] [--rows 32] [--out resources.json]

Exits 1 when the kernels at `fused.NUM_STAGES` / `fused.NUM_WARPS` exceed `--limit` (an H100's 232,448 bytes).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
os.environ.setdefault("TRITON_DEFAULT_FP_FUSION", "1")  # Triton's current default, stated (it warns when unset)

import jax  # noqa: E402
import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402
from jax import export  # noqa: E402
from jax._src.pallas.triton import pallas_call_registration as registration  # noqa: E402

from sppo_jax import fused  # noqa: E402
from sppo_jax import networks as nets  # noqa: E402

H100_SHARED = 232_448  # bytes of shared memory one block may use on an H100 (227 KB)


def triton_modules(group: int, rows: int = 32) -> dict:
    """{kernel name: Triton module text} of the forward, VJP and JVP kernels, lowered for CUDA at one program's
    shape (``group`` tiles of ``rows`` rows, a power of two)."""
    rng = np.random.default_rng(0)
    h = jnp.asarray(rng.normal(size=(group, rows, nets.HIDDEN)), jnp.float32)
    mask = jnp.ones((group, rows), bool)
    params = nets.Block(jnp.float32).init(jax.random.key(0), h, mask, lambda x: x, lambda x: x)["params"]
    modules, lower = {}, registration.lowering.lower_jaxpr_to_triton_module

    def capture(*args, **kwargs):
        result = lower(*args, **kwargs)
        text = result.module.operation.get_asm(enable_debug_info=False)
        modules[re.search(r"tt\.func public @(\w+)", text).group(1)] = text
        return result

    def gradient(h, p):
        return jax.grad(lambda h, p: jnp.sum(fused.fused_block(h, mask, p, group)), argnums=(0, 1))(h, p)

    def tangent(h, p):
        return jax.jvp(lambda a, b: fused.fused_block_tangent(a, mask, b, group), (h, p), (h, p))

    checks = [export.DisabledSafetyCheck.custom_call("__gpu$xla.gpu.triton")]
    registration.lowering.lower_jaxpr_to_triton_module = capture
    try:
        for fn in (gradient, tangent):
            export.export(jax.jit(fn), platforms=["cuda"], disabled_checks=checks)(h, params)
    finally:
        registration.lowering.lower_jaxpr_to_triton_module = lower
    return modules


def compile_kernel(text: str, stages: int, warps: int) -> dict:
    """Shared memory (bytes), registers per thread and spill bytes of one Triton module compiled for sm_90."""
    import triton
    from triton.backends.compiler import GPUTarget
    from triton.backends.nvidia import compiler as nvidia

    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "kernel.ttir")
        with open(path, "w") as f:
            f.write(text)
        kernel = triton.compile(
            path, target=GPUTarget("cuda", 90, 32), options={"num_warps": warps, "num_stages": stages}
        )
        ptx = os.path.join(tmp, "kernel.ptx")
        with open(ptx, "w") as f:
            f.write(kernel.asm["ptx"])
        report = subprocess.run(
            [nvidia.get_ptxas(90).path, "-v", "--gpu-name=sm_90a", ptx, "-o", os.devnull],
            capture_output=True,
            text=True,
            check=True,
        ).stderr
    spills = re.search(r"(\d+) bytes spill stores, (\d+) bytes spill loads", report)
    return {
        "shared_bytes": int(kernel.metadata.shared),
        "registers": int(re.search(r"Used (\d+) registers", report).group(1)),
        "spill_store_bytes": int(spills.group(1)),
        "spill_load_bytes": int(spills.group(2)),
        # matrix instructions: Hopper's warp-group MMA, or Ampere's (what Triton emits for fewer than 64 rows)
        "wgmma": kernel.asm["ptx"].count("wgmma.mma_async"),
        "mma_sync": kernel.asm["ptx"].count("mma.sync"),
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--stages", default="1,3", help="software-pipelining stages, comma-separated")
    ap.add_argument("--warps", default="4,8", help="warps per program, comma-separated")
    ap.add_argument("--group", type=int, default=fused.GROUP, help="tiles per program")
    ap.add_argument("--rows", type=int, default=32, help="rows per kernel tile (32, 64, 128: fused_tile_rows)")
    ap.add_argument("--limit", type=int, default=H100_SHARED, help="shared memory per block, bytes")
    ap.add_argument("--out", help="write the results as JSON here")
    args = ap.parse_args(argv)
    try:
        import triton  # noqa: F401
    except ImportError:
        sys.exit("tools/triton_resources.py needs the triton package: pip install triton")
    stages = [int(s) for s in args.stages.split(",")]
    warps = [int(w) for w in args.warps.split(",")]
    default = (fused.NUM_STAGES, fused.NUM_WARPS or 4)
    results = []
    for name, text in sorted(triton_modules(args.group, args.rows).items()):
        for s in sorted(set(stages) | {default[0]}):
            for w in sorted(set(warps) | {default[1]}):
                r = {"kernel": name, "stages": s, "warps": w, **compile_kernel(text, s, w)}
                r["fits"] = r["shared_bytes"] <= args.limit
                results.append(r)
                mark = " (fused.py's)" if (s, w) == default else ""
                print(
                    f"{name:18s} stages {s} warps {w:2d}: shared {r['shared_bytes']:>7,} B"
                    f"{'' if r['fits'] else ' > limit'}, {r['registers']} registers,"
                    f" spills {r['spill_store_bytes']:,} / {r['spill_load_bytes']:,} B stored / loaded,"
                    f" {r['wgmma']} wgmma / {r['mma_sync']} mma.sync{mark}",
                    flush=True,
                )
    if args.out:
        with open(args.out, "w") as f:
            json.dump({"group": args.group, "rows": args.rows, "limit": args.limit, "kernels": results}, f, indent=1)
    bad = [r["kernel"] for r in results if (r["stages"], r["warps"]) == default and not r["fits"]]
    if bad:
        print(f"over {args.limit:,} bytes of shared memory at fused.py's settings: {', '.join(bad)}", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
