"""The `lcp` command line: one entry point, one subcommand per job."""

from __future__ import annotations

import argparse
import sys


def _add_vm(sub) -> None:
    p = sub.add_parser(
        "vm", help="run a command inside a small VM with a real vcan0 (for kernels without CAN)",
        description="Boot Debian's kernel under QEMU with the host tree shared over 9p, bring up "
        "vcan0, run CMD there and return its exit code. Output streams live.",
    )
    p.add_argument("--timeout", type=float, default=600.0, help="hard limit in seconds (default 600)")
    p.add_argument("--accel", choices=["tcg", "kvm"], default=None,
                   help="tcg (software emulation, default; env LCP_VM_ACCEL) or kvm")
    p.add_argument("--mem", type=int, default=2048, help="guest memory in MiB (default 2048)")
    p.add_argument("-v", "--verbose", action="store_true", help="print the exit code and duration")
    p.add_argument("cmd", nargs=argparse.REMAINDER, help="-- CMD [ARGS...]")


def _add_bus(sub) -> None:
    p = sub.add_parser("bus", help="bring up a virtual CAN interface on this kernel")
    p.add_argument("action", choices=["up", "status"], help="up: create and raise IFACE; status: report")
    p.add_argument("iface", nargs="?", default="vcan0", help="interface name (default vcan0)")


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="lcp", description="lcp lane-change planner tools")
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")
    from lcptools import bench, demo, faults, fuzz, lint, mutate, runcmd, testrun, traces  # noqa: local import keeps --help fast
    from lcptools.sumo import cli as sumo_cli, sweep
    from lcptools.human import cli as human_cli

    demo.add_parser(sub)
    testrun.add_parser(sub)
    runcmd.add_parser(sub)
    traces.add_parsers(sub)
    sumo_cli.add_parser(sub)
    sweep.add_parser(sub)
    human_cli.add_parser(sub)
    human_cli.add_fit_parser(sub)
    bench.add_parser(sub)
    fuzz.add_parser(sub)
    faults.add_parser(sub)
    lint.add_parser(sub)
    mutate.add_parser(sub)
    _add_vm(sub)
    _add_bus(sub)
    return ap


def main(argv: list[str] | None = None) -> int:
    try:
        return _main(argv)
    except BrokenPipeError:  # e.g. `lcp decode ... | head`: the reader left, not an error
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


def _main(argv: list[str] | None) -> int:
    ap = build_parser()
    args = ap.parse_args(argv)
    if args.command == "vm":
        from lcptools import vm

        return vm.main(args)
    if args.command == "bus":
        from lcptools import bus

        return bus.main(args)
    return int(args.func(args))


if __name__ == "__main__":
    sys.exit(main())
