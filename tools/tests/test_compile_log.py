"""`tools/compile_log.py`: what a training call compiled and what came from the persistent compilation cache,
read from jax's own compiler log (a real jax process here, so a change of jax's messages fails this test)."""

import json
import logging
import os
import subprocess
import sys

import compile_log

TOOLS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# one jitted program compiled with a cache that keeps everything (threshold 0 s): compiled, then a hit
SCRIPT = """
import json, sys
import jax, jax.numpy as jnp
jax.config.update("jax_compilation_cache_dir", sys.argv[1])
jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.0)
import compile_log
with compile_log.capture() as log:
    log.phase = "step"
    jax.jit(lambda x: jnp.sin(x) * 2.0 + x.sum())(jnp.ones(7)).block_until_ready()
print(json.dumps(log.events))
"""


def _events(cache_dir):
    p = subprocess.run(
        [sys.executable, "-c", SCRIPT, str(cache_dir)], capture_output=True, text=True, cwd=TOOLS, timeout=300
    )
    assert p.returncode == 0, p.stderr[-3000:]
    return {e["program"]: e for e in json.loads(p.stdout.strip().splitlines()[-1])}


def test_compiled_then_loaded_from_the_cache(tmp_path):
    first = _events(tmp_path / "cache")["jit__lambda"]
    assert first["cache"] == "compiled" and first["phase"] == "step" and first["seconds"] >= 0
    assert first["written"] is True and "not_written" not in first
    assert len(first["key"]) == 16
    # the parts of the key, so that two calls with different keys show what changed
    for part in ("computation", "jax_lib version", "backend version", "XLA flags", "compile_options"):
        assert len(first["key_parts"][part]) == 16, first["key_parts"]
    again = _events(tmp_path / "cache")["jit__lambda"]  # a new process: the program comes from the cache
    assert again == {"phase": "step", "program": "jit__lambda", "cache": "hit", "key": first["key"]}
    # another cache folder: compiled again, under another key, and the parts say why: jax writes the folder's
    # XLA autotuning cache path into the compile options
    other = _events(tmp_path / "other")["jit__lambda"]
    assert other["cache"] == "compiled" and other["key"] != first["key"] and other["written"]
    assert [k for k in first["key_parts"] if other["key_parts"][k] != first["key_parts"][k]] == ["compile_options"]


def test_capture_restores_the_loggers_and_passes_warnings_on():
    seen = []

    class Keep(logging.Handler):
        def emit(self, record):
            seen.append(record.getMessage())

    parent, compiler = logging.getLogger("jax._src"), logging.getLogger("jax._src.compiler")
    keep = Keep(logging.DEBUG)
    parent.addHandler(keep)
    before = (compiler.level, compiler.propagate)
    try:
        with compile_log.capture() as log:
            compiler.debug("Persistent compilation cache hit for 'jit_f' with key 'jit_f-%s'", "ab" * 32)
            compiler.warning("Error reading persistent compilation cache entry for 'jit_f'")
            log.phase = "later"  # a miss, compiled (2.5 s) and not written, as jax logs it when its cache is off
            compiler.debug("PERSISTENT COMPILATION CACHE MISS for 'jit_g' with key 'jit_g-%s'", "cd" * 32)
            compiler.debug("'jit_g' took at least 1.00 seconds to compile (2.50s)")
            logging.getLogger("jax._src.compilation_cache").debug(
                "Not writing persistent cache entry with key %r since cache is disabled/not initialized",
                "jit_g-" + "cd" * 32,
            )
            # a program with host callbacks is never written (jax says so before it logs the compile time)
            compiler.debug("PERSISTENT COMPILATION CACHE MISS for 'jit_h' with key 'jit_h-%s'", "ef" * 32)
            compiler.debug(
                "Not writing persistent cache entry for 'jit_h' because it uses host callbacks "
                "(e.g. from jax.debug.print or breakpoint)"
            )
            compiler.debug("Not writing persistent cache entry for 'jit_small' because it took < 1.00 seconds")
        assert log.events == [
            {"phase": "start", "program": "jit_f", "cache": "hit", "key": "ab" * 8},
            {
                "phase": "later",
                "program": "jit_g",
                "cache": "compiled",
                "seconds": 2.5,
                "key": "cd" * 8,
                "key_parts": {},
                "written": False,
                "not_written": "cache is disabled/not initialized",
            },
            {
                "phase": "later",
                "program": "jit_h",
                "cache": "compiled",
                "seconds": None,
                "key": "ef" * 8,
                "key_parts": {},
                "written": False,
                "not_written": "it uses host callbacks (e.g. from jax.debug.print or breakpoint)",
            },
        ]
        assert log.lines() == [
            "start: jit_f from the cache",
            "later: jit_g compiled (2 s, key cdcdcdcdcdcdcdcd, not cached: cache is disabled/not "
            "initialized), jit_h compiled (key efefefefefefefef, not cached: it uses host callbacks "
            "(e.g. from jax.debug.print or breakpoint))",
        ]
        # the DEBUG message stayed with the log; the warning reached the handlers above, once
        assert seen == ["Error reading persistent compilation cache entry for 'jit_f'"]
        assert (compiler.level, compiler.propagate) == before and log not in compiler.handlers
    finally:
        parent.removeHandler(keep)


def test_the_command_line_runs_a_script_and_appends_its_events(tmp_path):
    """`python tools/compile_log.py --out FILE SCRIPT ARGS`: the script runs as __main__ with its own arguments and
    exit status, and what it compiled lands in FILE as JSON lines."""
    script = tmp_path / "job.py"
    script.write_text(
        "import sys\n"
        + SCRIPT.split("with compile_log")[0].replace("import compile_log\n", "")
        + "jax.jit(lambda x: jnp.cos(x) + 3.0)(jnp.ones(5)).block_until_ready()\nsys.exit(3)\n"
    )
    out = tmp_path / "compile.jsonl"
    p = subprocess.run(
        [
            sys.executable,
            os.path.join(TOOLS, "compile_log.py"),
            "--out",
            str(out),
            str(script),
            str(tmp_path / "cache"),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert p.returncode == 3, p.stderr[-3000:]
    events = [json.loads(x) for x in out.read_text().splitlines()]
    lam = [e for e in events if e["program"] == "jit__lambda"]
    assert len(lam) == 1 and lam[0]["cache"] == "compiled" and lam[0]["phase"] == "start"
    assert "[compile] start: " in p.stderr and "jit__lambda compiled" in p.stderr
