"""lcptools: the Python side of lcp (build/test runner, VM with a real vcan0, bus tools)."""

__version__ = "0.1.0"
