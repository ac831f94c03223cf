"""Which programs a process compiled and which it loaded from JAX's persistent compilation cache.

A training run continued call after call on one warm machine should load every program from the compile cache
after the first call; when one compiles again instead, this log says why. For every program the cache served,
that took at least ``jax_persistent_cache_min_compile_time_secs`` to compile, or that jax would not write for
another reason (host callbacks), it records the program's name, the phase of the run, hit or compiled (with the
seconds), the cache key and, for a compiled one, whether it was written to the cache and the hash of each part of
the key (computation, jaxlib, backend, XLA flags, compile options, accelerator, ...): two calls whose keys differ
show which part changed.

The source is jax's own DEBUG log of the compiler (``jax._src.compiler``: cache hit / miss / compile time), of the
cache (``jax._src.compilation_cache``: written or not) and of the key (``jax._src.cache_key``: the per-part
hashes); those messages are jax's private text, so a jax upgrade may change them (tools/tests/test_compile_log.py
runs a real jax process to notice). Nothing is recorded when the persistent cache is off.

Use it around any command, e.g. a resumed training call:

    python tools/compile_log.py --out runs/RUN/compile.jsonl -m experiments.cli train --resume runs/RUN

or in code: ``with compile_log.capture() as log: ...; log.events``.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import logging
import re
import runpy
import sys

_LOGGERS = ("jax._src.compiler", "jax._src.compilation_cache", "jax._src.cache_key")
_HIT = re.compile(r"Persistent compilation cache hit for '([^']+)' with key '([^']+)'")
_MISS = re.compile(r"PERSISTENT COMPILATION CACHE MISS for '([^']+)' with key '([^']+)'")
_SLOW = re.compile(r"'([^']+)' took at least \S+ seconds to compile \(([0-9.]+)s\)")
_SKIP = re.compile(r"Not writing persistent cache entry for '([^']+)' because (.+)$")
_PART = re.compile(r"get_cache_key hash of serialized (.+): ([0-9a-f]+)$")
_WRITE = re.compile(r"Writing \S+ to persistent compilation cache with key '([^']+)'")
_NO_WRITE = re.compile(r"Not writing persistent cache entry with key '([^']+)' since (.+)$")


def _short(key: str) -> str:
    """The hash of a cache key (``<module>-<sha256 hex>``), first 16 hex digits."""
    return key.rsplit("-", 1)[-1][:16]


class CompileLog(logging.Handler):
    """A logging handler that turns jax's compiler messages into events (dicts): ``phase``, ``program``,
    ``cache`` ("hit" or "compiled"), ``seconds``, ``key_parts`` and ``written`` (compiled: whether it went into the
    cache; ``not_written`` gives jax's reason when not), ``key``. Set
    ``phase`` before each part of the run; use `capture` to install it."""

    def __init__(self):
        super().__init__(logging.DEBUG)
        self.phase = "start"
        self.events: list[dict] = []
        self._parts: dict[str, str] = {}  # the per-part hashes of the key being computed
        self._missed: dict[str, tuple[str, dict]] = {}  # program -> (key, parts) of a miss not yet compiled
        self.silenced: set[str] = set()  # loggers `capture` stopped propagating: their warnings are passed on here

    def emit(self, record: logging.LogRecord) -> None:
        if record.name in self.silenced and record.levelno >= logging.WARNING:
            logging.getLogger("jax._src").handle(record)
        try:
            msg = record.getMessage()
        except Exception:  # a malformed record of someone else's: not ours to fail on
            return
        if m := _PART.search(msg):
            self._parts[m[1]] = m[2][:16]
        elif m := _MISS.search(msg):
            self._missed[m[1]] = (_short(m[2]), self._parts)
            self._parts = {}
        elif m := _SKIP.search(msg):
            key, parts = self._missed.pop(m[1], (None, {}))
            if not m[2].startswith("it took <"):  # (compiled faster than the cache's threshold: not listed)
                self.events.append(
                    {
                        "phase": self.phase,
                        "program": m[1],
                        "cache": "compiled",
                        "seconds": None,
                        "key": key,
                        "key_parts": parts,
                        "written": False,
                        "not_written": m[2],
                    }
                )
        elif m := _HIT.search(msg):
            self.events.append({"phase": self.phase, "program": m[1], "cache": "hit", "key": _short(m[2])})
            self._parts = {}
        elif m := _SLOW.search(msg):
            key, parts = self._missed.pop(m[1], (None, {}))
            self.events.append(
                {
                    "phase": self.phase,
                    "program": m[1],
                    "cache": "compiled",
                    "seconds": float(m[2]),
                    "key": key,
                    "key_parts": parts,
                }
            )
        elif m := _WRITE.search(msg):  # the compiled program just listed went into the cache
            self._mark(_short(m[1]), written=True)
        elif m := _NO_WRITE.search(msg):  # ... or did not (cache not initialised, entry too small)
            self._mark(_short(m[1]), written=False, not_written=m[2])

    def _mark(self, key: str, **what) -> None:
        for e in reversed(self.events):
            if e["cache"] == "compiled" and e["key"] == key:
                e.update(what)
                return

    def lines(self) -> list[str]:
        """One line per phase: ``init: jit_init compiled (41 s, key 3fa2...), jit_to_model_fields from the cache``."""
        phases: dict[str, list[str]] = {}
        for e in self.events:
            what = (
                f"{e['program']} from the cache"
                if e["cache"] == "hit"
                else f"{e['program']} compiled ("
                f"{'' if e['seconds'] is None else format(e['seconds'], '.0f') + ' s, '}key {e['key']}"
                f"{'' if e.get('written', True) else ', not cached: ' + e.get('not_written', '?')})"
            )
            phases.setdefault(e["phase"], []).append(what)
        return [f"{phase}: {', '.join(items)}" for phase, items in phases.items()]


@contextlib.contextmanager
def capture():
    """Install a `CompileLog` on jax's compiler loggers for the ``with`` block. Loggers that were quieter than
    DEBUG are lowered to DEBUG and kept from propagating (so a root handler does not print them), then restored."""
    log = CompileLog()
    saved = []
    for name in _LOGGERS:
        lg = logging.getLogger(name)
        saved.append((lg, lg.level, lg.propagate))
        if lg.getEffectiveLevel() > logging.DEBUG:  # the user did not ask for these messages: only we see them
            lg.setLevel(logging.DEBUG)
            lg.propagate = False
            log.silenced.add(name)
        lg.addHandler(log)
    try:
        yield log
    finally:
        for lg, level, propagate in saved:
            lg.removeHandler(log)
            lg.setLevel(level)
            lg.propagate = propagate


def main(argv=None) -> int:
    """Run a Python script or ``-m module`` (with its arguments) under `capture`; print one line per phase and
    append the events, one JSON object per line, to ``--out``. Returns the command's exit status."""
    p = argparse.ArgumentParser(description="what a Python command compiled and what came from jax's cache")
    p.add_argument("--out", default=None, help="append the events here as JSON lines (default: print only)")
    p.add_argument("command", nargs=argparse.REMAINDER, help="SCRIPT [ARGS...] or -m MODULE [ARGS...]")
    args = p.parse_args(argv)
    cmd = args.command
    if not cmd or (cmd[0] == "-m" and len(cmd) < 2):
        p.error("give a script or -m MODULE to run")
    code = 0
    saved = sys.argv
    with capture() as log:
        try:
            if cmd[0] == "-m":
                sys.argv = cmd[1:]
                runpy.run_module(cmd[1], run_name="__main__", alter_sys=True)
            else:
                sys.argv = cmd
                runpy.run_path(cmd[0], run_name="__main__")
        except SystemExit as e:  # the command's own exit: its status is ours, the log is still written
            code = e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
        finally:
            sys.argv = saved
    for line in log.lines():
        print(f"[compile] {line}", file=sys.stderr)
    if args.out:
        with open(args.out, "a") as fh:
            for e in log.events:
                fh.write(json.dumps(e) + "\n")
    return code


if __name__ == "__main__":
    sys.exit(main())
