"""Loading and evaluating an hour-long measured record: time and peak memory (not a test).

Generates a one-hour record (400 samples/s, time column and x, y, z, %.9g: about 60 MB of
CSV) in a temporary folder, then, each in a fresh Python process so that its peak resident
memory is its own:

* ``numpy.loadtxt`` of the file (the reference speed of a text reader),
* ``platform_suspension.excitation.load`` of the file,
* ``platform-suspension evaluate FILE`` (start-up, load, ISO 2631-1 evaluation, table),
* a Python process that only starts (the start-up cost in both figures).

    python benchmarks/bench_loader.py [--duration S] [--fs FS] [--columns 3|4]

Targets: ``evaluate`` within 4 x the ``numpy.loadtxt`` time plus start-up, and under 700 MB of
peak resident memory.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

_MEASURE = """
import resource, sys, time
t = time.perf_counter()
{body}
elapsed = time.perf_counter() - t
try:  # this program's own high-water mark (ru_maxrss can carry over the parent's through exec)
    with open("/proc/self/status") as fh:
        peak_kb = next(int(line.split()[1]) for line in fh if line.startswith("VmHWM:"))
except (OSError, StopIteration):
    peak_kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(elapsed, peak_kb)
"""


def _run(body: str) -> tuple[float, float, float]:
    """(wall time of the whole process [s], time of `body` [s], peak RSS [MB]) of a fresh process."""
    t = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", _MEASURE.format(body=body)], capture_output=True, text=True,
                         check=True).stdout.split()
    total = time.perf_counter() - t
    return total, float(out[-2]), float(out[-1]) / 1024.0


def _write_record(path: Path, duration_s: float, fs: float, with_time: bool) -> None:
    import numpy as np

    n = int(round(duration_s * fs))
    rng = np.random.default_rng(1)
    t = np.arange(n) / fs
    columns = [rng.normal(0.0, 0.5, n), rng.normal(0.0, 0.5, n), 9.81 + rng.normal(0.0, 0.4, n)]
    header = "x,y,z"
    if with_time:
        columns.insert(0, t)
        header = "time_s,x,y,z"
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(f"# fs = {fs:g}\n")
        np.savetxt(fh, np.column_stack(columns), fmt="%.9g", delimiter=",", header=header, comments="")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=3600.0, help="record length [s] (default 3600)")
    parser.add_argument("--fs", type=float, default=400.0, help="sampling rate [samples/s] (default 400)")
    parser.add_argument("--columns", type=int, choices=(3, 4), default=4, help="3 (x, y, z) or 4 (with time)")
    args = parser.parse_args()
    os.environ.setdefault("NUMBA_CACHE_DIR", os.path.join(os.path.dirname(__file__), "..", ".numba_cache"))

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "hour.csv"
        t = time.perf_counter()
        _write_record(path, args.duration, args.fs, args.columns == 4)
        size = path.stat().st_size / 1e6
        print(f"record: {args.duration:g} s at {args.fs:g} samples/s, {args.columns} columns, {size:.1f} MB "
              f"(written in {time.perf_counter() - t:.1f} s)")
        startup = _run("pass")
        rows = {
            "python start-up": startup,
            "numpy.loadtxt": _run(f"import numpy as np; np.loadtxt({str(path)!r}, delimiter=',', skiprows=2)"),
            "excitation.load": _run(f"from platform_suspension.excitation import load; load({str(path)!r})"),
            # The command's own entry point, in-process: start-up, imports, load, evaluation, table.
            "evaluate (CLI)": _run(
                "import contextlib, io\n"
                "from platform_suspension.cli import main\n"
                "with contextlib.redirect_stdout(io.StringIO()):\n"
                "    try:\n"
                f"        main(['evaluate', {str(path)!r}])\n"
                "    except SystemExit as exc:\n"
                "        assert not exc.code, exc.code"
            ),
        }
        print(f"{'step':<18} {'process [s]':>12} {'work [s]':>10} {'peak RSS [MB]':>14}")
        for name, (total, work, rss) in rows.items():
            print(f"{name:<18} {total:>12.2f} {work:>10.2f} {rss:>14.0f}")
        ratio = rows["evaluate (CLI)"][0] / (rows["numpy.loadtxt"][1] + startup[0])
        print(f"evaluate process / (numpy.loadtxt + start-up) = {ratio:.2f} (target <= 4); "
              f"evaluate peak RSS {rows['evaluate (CLI)'][2]:.0f} MB (target < 700)")


if __name__ == "__main__":
    main()
