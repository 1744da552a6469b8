"""Compile the kernels a study needs into numba's cache, in parallel processes.

numba compiles on one core. ``python -m platform_suspension.simulation.precompile`` (``make``
runs it before the demo and the tests) runs each statement below in its own process, all at
once: the element scheme (one run and a batch) and the linear fast path, into numba's cache
(``NUMBA_CACHE_DIR``), from which every later process loads them. With a warm cache it only
loads them (seconds). The form for models written outside the package compiles on first use.
"""

from __future__ import annotations

import subprocess
import sys
import time

#: Statements that compile the kernels, each run in a process of its own.
COMPILE_STATEMENTS = tuple(
    f"from platform_suspension.simulation.structure_run import compile_kernels; compile_kernels({part!r})"
    for part in ("scheme", "linear"))


def compile_in_parallel(statements=COMPILE_STATEMENTS) -> float:
    """Run each statement in its own Python process, all at once; the wall time [s].

    Raises
    ------
    RuntimeError
        When a process fails (its error is on standard error).
    """
    start = time.perf_counter()
    processes = [subprocess.Popen([sys.executable, "-c", statement]) for statement in statements]
    failed = [statement for statement, process in zip(statements, processes) if process.wait() != 0]
    if failed:
        raise RuntimeError(f"compiling the kernels of {'; '.join(failed)} failed (the error is above)")
    return time.perf_counter() - start


def main() -> int:
    try:
        elapsed = compile_in_parallel()
    except RuntimeError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    print(f"compiled kernels ready ({elapsed:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
