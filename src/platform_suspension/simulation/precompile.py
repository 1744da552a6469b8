"""Compile every kernel that loads eagerly and the element scheme's, one process each, at the same time.

numba compiles on one core; a fresh installation's first run otherwise compiles the unit's
kernels and the element scheme's (every platform file's and the 3-DOF plate's) one after the
other (minutes). ``python -m platform_suspension.simulation.precompile`` (``make`` runs it
before the demo and the tests) compiles each group of modules below and each statement in its
own process, all at once, into numba's cache (``NUMBA_CACHE_DIR``), from which every later
process loads them. With a warm cache it only loads them (seconds).
"""

from __future__ import annotations

import subprocess
import sys
import time

#: Modules whose kernels compile when they load, in groups that compile independently (the
#: shared helpers they all use compile in each group's process, a few seconds).
KERNEL_GROUPS = (
    ("platform_suspension.simulation.unit_kernels", "platform_suspension.simulation.stroke"),
)
#: Statements that compile the lazily compiled kernels of platform files and the 3-DOF plate (the
#: element scheme, its batch and the linear fast path), run in a process of their own beside the
#: groups.
LAZY_KERNELS = ("from platform_suspension.simulation.structure_run import compile_kernels; compile_kernels()",)


def compile_in_parallel(groups=KERNEL_GROUPS, statements=LAZY_KERNELS) -> float:
    """Import each group of modules in its own Python process, and run each statement in one,
    all at once; the wall time [s].

    Raises
    ------
    RuntimeError
        When a process fails (its error is on standard error).
    """
    start = time.perf_counter()
    commands = ["import " + ", ".join(group) for group in groups] + list(statements)
    processes = [subprocess.Popen([sys.executable, "-c", command]) for command in commands]
    failed = [command for command, process in zip(commands, processes) if process.wait() != 0]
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
