# SPDX-License-Identifier: Apache-2.0
"""Child processes of the tools: stderr drained continuously (a child that writes more
than a pipe buffer of warnings must never block), and readiness waited for, not slept."""

from __future__ import annotations

import subprocess
import threading
from collections import deque
from typing import IO


class StderrDrain:
    """Reads a child's stderr on a thread as it comes. Keeps the first `head` and the
    last `tail` lines and counts every line, so a flood costs bounded memory and loses
    nothing but the middle (which is counted)."""

    def __init__(self, stream: IO[str] | None, head: int = 50, tail: int = 200, echo: bool = False) -> None:
        self.head: list[str] = []
        self.tail: deque[str] = deque(maxlen=tail)
        self.lines = 0
        self._head_max = head
        self._echo = echo
        self._cond = threading.Condition()
        self._ended = stream is None
        self._thread: threading.Thread | None = None
        if stream is not None:
            self._thread = threading.Thread(target=self._pump, args=(stream,), daemon=True)
            self._thread.start()

    def _pump(self, stream: IO[str]) -> None:
        for line in stream:
            with self._cond:
                self.lines += 1
                if len(self.head) < self._head_max:
                    self.head.append(line)
                else:
                    self.tail.append(line)
                self._cond.notify_all()
            if self._echo:
                print(line, end="", flush=True)
        with self._cond:
            self._ended = True
            self._cond.notify_all()

    def wait_for(self, text: str, timeout_s: float) -> bool:
        """Wait until a line containing `text` was read (or the stream ended)."""
        def seen() -> bool:
            return any(text in ln for ln in self.head) or any(text in ln for ln in self.tail)

        with self._cond:
            self._cond.wait_for(lambda: seen() or self._ended, timeout=timeout_s)
            return seen()

    def alive(self) -> bool:
        return self._thread is not None and self._thread.is_alive()

    def join(self, timeout_s: float = 5.0) -> None:
        if self._thread is not None:
            self._thread.join(timeout=timeout_s)

    def text(self) -> str:
        skipped = self.lines - len(self.head) - len(self.tail)
        mid = [f"... {skipped} lines not kept ...\n"] if skipped > 0 else []
        return "".join(self.head + mid + list(self.tail))


def stop(proc: subprocess.Popen, timeout_s: float = 20.0) -> int:
    """SIGTERM, then SIGKILL after timeout_s; the exit code."""
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    return int(proc.returncode)
