# SPDX-License-Identifier: Apache-2.0
"""`lcp vm` and the CLI: exit codes, one-line failure reasons, honest --help."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

from lcptools.paths import ROOT

LCP = [sys.executable, "-m", "lcptools"]


def run(*args: str, env: dict[str, str] | None = None, timeout: float = 300) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*LCP, *args], capture_output=True, text=True, timeout=timeout, cwd=ROOT,
                          env={**os.environ, **(env or {})})


def test_vm_returns_the_commands_exit_code() -> None:
    r = run("vm", "--timeout", "240", "--", "sh", "-c", "uname -r; exit 3")
    assert r.returncode == 3, r.stdout + r.stderr
    assert "lcp-vm: guest kernel" in r.stdout


def test_vm_bad_kernel_cache_is_one_line(tmp_path: Path) -> None:
    real = Path(os.path.expanduser("~/.cache/lcp/vm"))
    pkg = (real / "kernel-package").read_text().strip() if (real / "kernel-package").exists() else None
    if pkg is None:
        import lcptools.vm as vm

        pkg = vm.resolve_kernel_package()
    version = pkg.removeprefix("linux-image-")
    fake = tmp_path / "vm" / pkg / "boot"
    fake.mkdir(parents=True)
    (tmp_path / "vm" / "kernel-package").write_text(pkg + "\n")
    (fake / f"vmlinuz-{version}").write_bytes(b"not a kernel")
    r = run("vm", "--", "true", env={"LCP_CACHE": str(tmp_path)}, timeout=60)
    assert r.returncode == 125
    assert r.stderr.count("\n") == 1 and "bad kernel cache" in r.stderr, r.stderr


def test_vm_missing_qemu_is_one_line(tmp_path: Path) -> None:
    # A PATH with the tools lcp needs but without qemu.
    bindir = tmp_path / "bin"
    bindir.mkdir()
    for tool in ("apt-cache", "dpkg", "cpio", "gzip", "find"):
        p = shutil.which(tool)
        if p:
            (bindir / tool).symlink_to(p)
    r = run("vm", "--", "true", env={"PATH": str(bindir)}, timeout=60)
    assert r.returncode == 125
    assert "qemu-system-x86_64 not found" in r.stderr


def test_vm_needs_a_command() -> None:
    r = run("vm")
    assert r.returncode == 2 and "give a command" in r.stderr


def test_vm_forward_needs_a_port() -> None:
    r = run("vm", "--forward", "70000", "--", "true", timeout=60)
    assert r.returncode == 2 and r.stderr.strip() == "lcp vm: --forward 70000: a TCP port is 1..65535"


def test_help_lists_every_subcommand() -> None:
    r = run("--help")
    assert r.returncode == 0
    for cmd in ("demo", "test", "run", "decode", "record", "replay", "bench", "vm", "bus"):
        assert cmd in r.stdout
    for cmd in ("demo", "test", "run", "decode", "record", "replay", "bench", "vm", "bus"):
        assert run(cmd, "--help").returncode == 0


def test_bus_up_explains_missing_can() -> None:
    from lcptools.bus import kernel_has_can

    r = run("bus", "up", "vcan7")
    if not kernel_has_can():
        assert r.returncode == 1 and "no CAN support" in r.stderr
    else:
        assert r.returncode in (0, 1)


def test_bootstrap_without_root_prints_the_command(tmp_path: Path) -> None:
    """tools/lcp as an unprivileged user with a package missing: the exact apt-get
    command, exit 1, nothing installed."""
    import tempfile

    d = Path(tempfile.mkdtemp(prefix="lcp-apt-", dir="/tmp"))  # readable by the unprivileged user
    d.chmod(0o755)
    apt = d / "apt.txt"
    apt.write_text("# test list\ncmake\nlcp-no-such-package\n")
    apt.chmod(0o644)
    table = d / "deps.txt"  # `--help` needs the list above (the real table: python3 and python3-venv)
    table.write_text("help: @all +core\n")
    table.chmod(0o644)
    # A copy of the script where that user can read it, wherever this checkout lives.
    (d / "tools").mkdir(mode=0o755)
    script = d / "tools" / "lcp"
    shutil.copy(ROOT / "tools" / "lcp", script)
    script.chmod(0o755)
    r = subprocess.run(["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", str(script),
                        "--help"], capture_output=True, text=True, timeout=60,
                       env={"PATH": "/usr/bin:/bin", "LCP_APT_LIST": str(apt), "LCP_DEPS_FILE": str(table)})
    assert r.returncode == 1, r.stdout + r.stderr
    assert "missing Debian packages: lcp-no-such-package" in r.stderr
    assert "apt-get update && apt-get install -y --no-install-recommends lcp-no-such-package" in r.stderr
    shutil.rmtree(d)
