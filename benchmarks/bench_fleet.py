"""Fleet throughput: designs x records per second, in process and on a local Dask cluster (not a test).

Generates fleets of 10 and 100 records of 60 s (400 samples/s, x and y) as CSV files in a
temporary folder, one record at a time, then evaluates a block of designs of the passive and
the MR (Bouc-Wen) x unit over 20 s of every record (the study's T, from 10 s), streaming the
records (at most a few in memory at once):

* in process (compiled batch, all local cores), and
* on a local Dask cluster of 2 single-threaded worker processes (records scattered once,
  tasks of one record and one block of designs).

Prints designs x records per second, the Dask overhead in % of the in-process time, the peak
resident memory of this process and of the workers, and checks the results are bit-identical.

    python benchmarks/bench_fleet.py [--records 10,100] [--designs 16]
"""

from __future__ import annotations

import argparse
import resource
import tempfile
import time
from pathlib import Path

import numpy as np


def write_fleet(folder: Path, n: int, duration_s: float = 60.0, fs: float = 400.0) -> list[Path]:
    from platform_suspension import excitation

    paths = []
    for i in range(n):
        rng = np.random.default_rng(1000 + i)
        m = int(duration_s * fs)
        t = np.arange(m) / fs
        line = np.sin(2 * np.pi * (2.3 + 0.2 * rng.random()) * t + rng.uniform(0, 6))
        rec = excitation.from_arrays(fs, x=0.4 * line + rng.normal(0, 0.4, m),
                                     y=0.3 * line + rng.normal(0, 0.3, m), name=f"rec{i:03d}")
        paths.append(excitation.export_csv(rec, folder / f"rec{i:03d}.csv"))
    return paths


def peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def worker_peak_mb() -> float:
    import resource as r

    return r.getrusage(r.RUSAGE_SELF).ru_maxrss / 1024.0


def run(files, suspension, X, scheduler):
    from platform_suspension.study import load_study
    from platform_suspension.study.fleet import stream_fleet

    study = load_study()
    cases = {"x": study.case(suspension, "x")}
    t0 = time.perf_counter()
    out = [F for _, values in stream_fleet(files, study, ("x",), cases, X, start_s=10.0, duration_s=20.0,
                                           scheduler=scheduler) for _, F in values]
    return time.perf_counter() - t0, np.stack(out)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--records", default="10,100", help="fleet sizes, comma-separated")
    parser.add_argument("--designs", type=int, default=16, help="designs per record")
    args = parser.parse_args()
    from platform_suspension.study.scheduler import DaskScheduler, LocalScheduler

    designs = {
        "passive": np.column_stack([np.linspace(3000, 6000, args.designs), np.linspace(200, 2500, args.designs)]),
        "mr": np.column_stack([np.linspace(3000, 6000, args.designs), np.linspace(0.0, 2.25, args.designs)]),
    }
    sizes = [int(s) for s in args.records.split(",")]
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        t0 = time.perf_counter()
        files = write_fleet(folder, max(sizes))
        print(f"wrote {len(files)} records of 60 s in {time.perf_counter() - t0:.1f} s")
        local = LocalScheduler()
        run(files[:1], "passive", designs["passive"][:2], local)  # warm the compiled kernels
        run(files[:1], "mr", designs["mr"][:2], local)
        with DaskScheduler(n_workers=2) as dask:
            run(files[:2], "passive", designs["passive"][:2], dask)
            run(files[:2], "mr", designs["mr"][:2], dask)
            print(f"{'suspension':<10} {'records':>7} {'designs':>7} {'local [1/s]':>12} {'dask [1/s]':>11} "
                  f"{'dask overhead':>13} {'identical':>9}")
            for suspension in ("passive", "mr"):
                X = designs[suspension]
                for n in sizes:
                    t_local, F_local = run(files[:n], suspension, X, local)
                    t_dask, F_dask = run(files[:n], suspension, X, dask)
                    work = n * X.shape[0]
                    print(f"{suspension:<10} {n:>7} {X.shape[0]:>7} {work / t_local:>12.1f} {work / t_dask:>11.1f} "
                          f"{100 * (t_dask / t_local - 1):>12.1f}% {str(np.array_equal(F_local, F_dask)):>9}")
            workers = dask.client.run(worker_peak_mb)
        print(f"peak resident memory: this process {peak_mb():.0f} MB; workers "
              + ", ".join(f"{v:.0f} MB" for v in workers.values()))


if __name__ == "__main__":
    main()
