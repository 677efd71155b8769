# SPDX-License-Identifier: Apache-2.0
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
    p.add_argument("--forward", type=int, action="append", metavar="PORT",
                   help="forward TCP PORT on the host's 127.0.0.1 to the guest (repeatable; e.g. 8765 for "
                   "`lcp monitor --host 0.0.0.0` inside)")
    p.add_argument("cmd", nargs=argparse.REMAINDER, help="-- CMD [ARGS...]")


def _add_bus(sub) -> None:
    p = sub.add_parser("bus", help="bring up a virtual CAN interface on this kernel")
    p.add_argument("action", choices=["up", "status"], help="up: create and raise IFACE; status: report")
    p.add_argument("iface", nargs="?", default="vcan0", help="interface name (default vcan0)")


def build_parser() -> argparse.ArgumentParser:
    import lcptools

    ap = argparse.ArgumentParser(prog="lcp", description="lcp lane-change planner tools (README.md; "
                                 "`lcp COMMAND --help` for each command)")
    ap.add_argument("--version", action="version", version=f"lcp {lcptools.__version__}")
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")
    from lcptools import bench, demo, deps, docgen, faults, fuzz, lint, mutate, rules_doc, runcmd, secoc_cli, testrun, traces  # noqa: local import keeps --help fast
    from lcptools.sumo import cli as sumo_cli, sweep
    from lcptools.human import cli as human_cli
    from lcptools.formats import convert

    demo.add_parser(sub)
    testrun.add_parser(sub)
    runcmd.add_parser(sub)
    convert.add_parser(sub)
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
    secoc_cli.add_parser(sub)
    from lcptools import monitor, report  # noqa: the runs' report and live view
    report.add_parser(sub)
    monitor.add_parser(sub)
    rules_doc.add_parser(sub)
    _add_vm(sub)
    _add_bus(sub)
    deps.add_parser(sub)
    docgen.add_parser(sub)
    return ap


def _command(argv: list[str] | None) -> str:
    words = [a for a in (sys.argv[1:] if argv is None else argv) if not a.startswith("-")]
    return f"lcp {words[0]}" if words else "lcp"


def main(argv: list[str] | None = None) -> int:
    try:
        return _main(argv)
    except BrokenPipeError:  # e.g. `lcp decode ... | head`: the reader left, not an error
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except SystemExit as e:  # raise SystemExit("one-line message"): a user error, exit 2
        if isinstance(e.code, str):
            print(e.code, file=sys.stderr)
            return 2
        raise
    except KeyboardInterrupt:
        print(f"{_command(argv)}: interrupted", file=sys.stderr)
        return 130
    except OSError as e:  # a file the user named that is missing, unreadable, a folder, ...
        where = f": {e.filename}" if getattr(e, "filename", None) else ""
        print(f"{_command(argv)}{where}: {e.strerror or e}", file=sys.stderr)
        return 2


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
