"""Shrink the mujoco / mujoco-mjx wheels carried to the GPU machine (``.whl/``, from ../shared/tools/fetch_wheels.sh)
by dropping what training never imports: MuJoCo Studio and its GUI libraries (``mujoco/experimental/``, 16 of the
wheel's 27 MB) and MJX's test models (``mujoco/mjx/test_data/``, 6.5 of 7.3 MB). A call carries 64 MiB in all, so
this leaves room for a run's learner state (``learner.npz``, 17 MB for 3 crawler seeds) beside the wheels.

    python3 tools/gpu/slim_wheels.py .whl

Rewrites each matching wheel in place (its RECORD without the dropped files); running it again changes nothing.
"""

from __future__ import annotations

import glob
import os
import sys
import zipfile

DROP = ("mujoco/experimental/", "mujoco/mjx/test_data/")


def slim(path: str) -> tuple[int, int]:
    """Rewrite the wheel at ``path`` without the DROP folders. Returns (bytes before, bytes after)."""
    before = os.path.getsize(path)
    with zipfile.ZipFile(path) as src:
        names = src.namelist()
        if not any(n.startswith(DROP) for n in names):
            return before, before
        tmp = path + ".tmp"
        with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as dst:
            for info in src.infolist():
                if info.filename.startswith(DROP):
                    continue
                data = src.read(info)
                if info.filename.endswith(".dist-info/RECORD"):
                    lines = data.decode().splitlines(keepends=True)
                    data = "".join(x for x in lines if not x.startswith(DROP)).encode()
                dst.writestr(info, data, compress_type=zipfile.ZIP_DEFLATED)
    os.replace(tmp, path)
    return before, os.path.getsize(path)


def main(folder: str) -> int:
    wheels = sorted(glob.glob(os.path.join(folder, "mujoco*.whl")))
    if not wheels:
        print(f"no mujoco wheels in {folder}; run ../shared/tools/fetch_wheels.sh first", file=sys.stderr)
        return 1
    for w in wheels:
        a, b = slim(w)
        print(f"{os.path.basename(w)}: {a / 2**20:.1f} -> {b / 2**20:.1f} MiB")
    total = sum(os.path.getsize(p) for p in glob.glob(os.path.join(folder, "*.whl")))
    print(f"{folder}: {total / 2**20:.1f} MiB of wheels")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else ".whl"))
