"""The ``sppo`` command line: one entry point, one subcommand per job."""

from __future__ import annotations

import argparse
import sys

from morphologies._runtime import configure

configure()  # before anything imports jax or mujoco


class UsageError(Exception):
    """Bad input from the user: reported as one line and exit code 2, never a traceback."""


def _version() -> str:
    from importlib import metadata

    try:
        return metadata.version("sppo-jax")
    except metadata.PackageNotFoundError:  # running from a source tree
        import sppo_jax

        return sppo_jax.__version__


def cmd_list(args: argparse.Namespace) -> int:
    import envs_mjx

    print("tasks:")
    for name in envs_mjx.names():
        print(f"  {name}")
    try:
        from experiments import presets
    except ImportError:
        return 0
    print("presets:")
    for name, doc in presets.describe().items():
        print(f"  {name:<22s} {doc}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="sppo",
        description="Stackelberg PPO for morphology-control co-design (JAX + MuJoCo MJX).",
    )
    parser.add_argument("--version", action="version", version=f"sppo-jax {_version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    p = sub.add_parser("list", help="list the registered tasks and presets")
    p.set_defaults(func=cmd_list)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except UsageError as e:
        print(f"sppo: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("sppo: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
