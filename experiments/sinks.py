"""Where the metrics of a training chunk go: one JSON line per update and seed (metrics.jsonl), TensorBoard scalars
per seed, and a progress line (a `tqdm` bar on a terminal, plain lines in a log)."""

from __future__ import annotations

import dataclasses
import json
import math
import sys

import numpy as np


def clean(v) -> float | None:
    """``v`` as a JSON number: None for NaN and infinities (JSON has neither)."""
    v = float(v)
    return None if math.isnan(v) or math.isinf(v) else v


def fmt_s(s: float) -> str:
    """Seconds as 1h05m or 4m07s."""
    s = int(max(s, 0))
    return f"{s // 3600:d}h{(s % 3600) // 60:02d}m" if s >= 3600 else f"{s // 60:d}m{s % 60:02d}s"


@dataclasses.dataclass
class Chunk:
    """One jitted training chunk as the host sees it: its metrics ``{key: [seeds, updates]}``, the update before
    it, its seconds, and the evaluation ``{key: [seeds]}`` of its last update (None where none ran)."""

    metrics: dict
    start: int
    seconds: float
    evaluation: dict | None = None

    @property
    def size(self) -> int:
        return int(np.asarray(self.metrics["params_checksum"]).shape[1])

    @property
    def end(self) -> int:
        return self.start + self.size

    @property
    def collected(self) -> float:
        """The valid transitions the chunk collected, all seeds together."""
        return float(np.sum(np.asarray(self.metrics["train/valid_transitions"])))

    def records(self, seeds) -> list:
        """One metrics.jsonl row per seed and update (seed-major); the evaluation joins its last update's row."""
        m, n, rate = self.metrics, self.size, self.collected / self.seconds
        out = []
        for si, seed in enumerate(seeds):
            for j in range(n):
                rec = {
                    "update": self.start + j + 1,
                    "seed": seed,
                    "transitions": float(np.asarray(m["train/transitions"])[si, j]),
                    "time/chunk_s": self.seconds,
                    "time/transitions_per_s": rate,
                }
                rec.update({k: clean(v[si, j]) for k, v in m.items()})
                if self.evaluation is not None and j == n - 1:
                    rec.update({k: clean(v[si]) for k, v in self.evaluation.items()})
                out.append(rec)
        return out


class JsonlSink:
    """Appends the records to metrics.jsonl, flushed after every chunk (a killed run keeps what it logged)."""

    def __init__(self, path: str):
        self.file = open(path, "a")

    def write(self, records: list) -> None:
        self.file.writelines(json.dumps(r) + "\n" for r in records)
        self.file.flush()

    def close(self) -> None:
        self.file.close()


class TensorBoardSink:
    """Every float of a record as the scalar ``seed<N>/<key>`` over transitions (nothing without tensorboardX)."""

    def __init__(self, path: str):
        try:
            from tensorboardX import SummaryWriter
        except ImportError:  # pragma: no cover
            self.writer = None
        else:
            self.writer = SummaryWriter(path)

    def write(self, records: list) -> None:
        if self.writer is None:
            return
        for rec in records:
            for k, v in rec.items():
                if isinstance(v, float) and k not in ("update", "seed"):
                    self.writer.add_scalar(f"seed{rec['seed']}/{k}", v, rec["transitions"])

    def close(self) -> None:
        if self.writer is not None:
            self.writer.close()


class MetricSinks:
    """metrics.jsonl and TensorBoard together, closed on leaving the ``with`` block."""

    def __init__(self, metrics_path: str, tb_dir: str):
        self.sinks = (TensorBoardSink(tb_dir), JsonlSink(metrics_path))

    def write(self, records: list) -> None:
        for sink in self.sinks:
            sink.write(records)

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        for sink in self.sinks:
            sink.close()


class Progress:
    """The progress of a run, one update per step: a `tqdm` bar where ``log`` is `print` to a terminal, else one
    line per chunk through ``log``. ``log`` here prints the run's other messages without breaking the bar."""

    def __init__(self, tag: str, start: int, total: int, log=print, enabled: bool = True):
        self.tag, self.total, self.enabled, self._log = tag, total, enabled, log
        self.bar = None
        if enabled and log is print and sys.stdout.isatty():
            from tqdm import tqdm

            self.bar = tqdm(total=total, initial=start, desc=tag, unit="update", dynamic_ncols=True)

    def log(self, msg: str) -> None:
        if self.bar is not None:
            self.bar.write(msg)
        else:
            self._log(msg)

    def update(self, u: int, n: int, rate: float, eta: float, train_return: float, eval_return: float | None):
        """After a chunk of ``n`` updates that reached update ``u``: all seeds' transitions per second, the
        estimated seconds left, the mean training return of the last update and the latest evaluation's."""
        if not self.enabled:
            return
        if self.bar is not None:
            ev = f"  eval {eval_return:.2f}" if eval_return is not None else ""
            self.bar.set_postfix_str(f"{rate:.0f} transitions/s  train return {train_return:.2f}{ev}", refresh=False)
            self.bar.update(n)
        else:
            ev = f" eval {eval_return:9.2f}" if eval_return is not None else ""
            self._log(
                f"{self.tag} update {u:5d}/{self.total}  {rate:8.0f} transitions/s  "
                f"train return {train_return:9.2f}{ev}  ETA {fmt_s(eta)}"
            )

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        if self.bar is not None:
            self.bar.close()
