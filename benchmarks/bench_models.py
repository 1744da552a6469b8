"""Speed and accuracy of the compiled unit models against the SciPy reference (not a test).

For each suspension model, one 20 s run on the embedded cabin record (the study's window)
with the compiled engine and with the independent SciPy implementation
(:mod:`platform_suspension.simulation.reference`, LSODA, rtol 1e-6, max step one sample):
times, speed ratio and agreement of the study's metrics. Then the throughput of
:func:`simulate_batch` with 1 and 2 numba threads.

    python benchmarks/bench_models.py [--duration S] [--start S] [--candidates N] [--repeat N] [--no-reference]

Targets: compiled >= 200 x faster than SciPy with metrics within 0.5 %; the 220 kg
Bouc-Wen 20 s run under 5 ms; the batch scales over both cores.
"""

from __future__ import annotations

import argparse
import os
import time


def best_time(call, repeat: int, clock=time.process_time) -> float:
    """Shortest of `repeat` runs. The default clock is this process's CPU time: single-threaded
    runs are then timed without the share of the cores other processes take."""
    best = float("inf")
    for _ in range(repeat):
        t = clock()
        call()
        best = min(best, clock() - t)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0, help="simulated time [s] (default 20)")
    parser.add_argument("--start", type=float, default=10.0, help="window start in the record [s] (default 10)")
    parser.add_argument("--candidates", type=int, default=64, help="batch size (default 64)")
    parser.add_argument("--repeat", type=int, default=20, help="repeats of the compiled timings (default 20)")
    parser.add_argument("--no-reference", action="store_true",
                        help="skip the SciPy runs (about 10 minutes at 20 s, most of it the MR models')")
    args = parser.parse_args()
    os.environ.setdefault("NUMBA_CACHE_DIR", os.path.join(os.path.dirname(__file__), "..", ".numba_cache"))

    import numba
    import numpy as np
    from rich.console import Console
    from rich.table import Table

    from platform_suspension.errors import SimulationError
    from platform_suspension.excitation import excavator_cabin
    from platform_suspension.simulation import simulate, simulate_batch
    from platform_suspension.simulation.reference import simulate_reference
    from platform_suspension.models import MRBoucWen, MRLuGre, Passive, Skyhook

    console = Console(highlight=False, width=150)
    t0 = time.perf_counter()
    record = excavator_cabin()
    # The study's designs: passive optimum, a skyhook, the MR optima (default, calibrated sets).
    cases = [
        ("passive", Passive(4119.7, 1108.8), 220.0, "x"),
        ("skyhook", Skyhook(4119.7, 1500.0), 220.0, "x"),
        ("MR Bouc-Wen", MRBoucWen(3005.4, 1.08), 220.0, "x"),
        ("MR LuGre", MRLuGre(3010.7, 3.02), 170.0, "y"),
    ]
    for _, suspension, mass, axis in cases:  # compile or load every kernel once
        simulate(suspension, mass, record.axis(axis), 1.0, start=args.start).metrics()
        simulate_batch(suspension, {"k": [suspension.k]}, mass, record.axis(axis), 1.0, start=args.start)
    console.print(f"warm-up (record, imports, kernels): {time.perf_counter() - t0:.1f} s; {os.cpu_count()} CPUs, "
                  f"numba {numba.__version__}, threading layer {numba.threading_layer()}")

    table = Table(title=f"one {args.duration:g} s run, {record.fs:g} samples/s (window from {args.start:g} s); "
                        f"CPU times, best of {args.repeat}")
    for column in ("model", "sub-steps", "SciPy [s]", "compiled [ms]", "with metrics [ms]", "speed ratio",
                   "a_w deviation [%]", "d_rms deviation [%]"):
        table.add_column(column, justify="left" if column == "model" else "right")
    for name, suspension, mass, axis in cases:
        base = record.axis(axis)
        compiled = best_time(lambda: simulate(suspension, mass, base, args.duration, start=args.start), args.repeat)
        with_metrics = best_time(
            lambda: simulate(suspension, mass, base, args.duration, start=args.start).metrics(), args.repeat)
        result = simulate(suspension, mass, base, args.duration, start=args.start)
        m = result.metrics()
        if args.no_reference:
            table.add_row(name, str(result.substeps), "-", f"{1e3 * compiled:.2f}", f"{1e3 * with_metrics:.2f}",
                          "-", "-", "-")
            continue
        t = time.process_time()
        try:
            ref = simulate_reference(suspension, mass, base, args.duration, start=args.start)
        except SimulationError as exc:
            table.add_row(name, str(result.substeps), "stalled", f"{1e3 * compiled:.2f}", f"{1e3 * with_metrics:.2f}",
                          "-", "-", "-")
            console.print(f"note: {exc}")
            continue
        scipy_time = time.process_time() - t
        mr = ref.metrics()
        table.add_row(
            name, str(result.substeps), f"{scipy_time:.2f}", f"{1e3 * compiled:.2f}", f"{1e3 * with_metrics:.2f}",
            f"{scipy_time / compiled:,.0f}",
            f"{100 * (m.weighted_rms_acceleration / mr.weighted_rms_acceleration - 1):+.4f}",
            f"{100 * (m.rms_relative_displacement / mr.rms_relative_displacement - 1):+.4f}",
        )
    console.print(table)

    batch = Table(title=f"simulate_batch, {args.candidates} candidates of {args.duration:g} s (wall-clock, best of 3)")
    for column in ("model", "1 thread [designs/s]", f"{numba.config.NUMBA_NUM_THREADS} threads [designs/s]",
                   "speed-up"):
        batch.add_column(column, justify="left" if column == "model" else "right")
    threads = numba.get_num_threads()
    for name, suspension, mass, axis in cases:
        base = record.axis(axis)
        designs = {"k": np.linspace(3000.0, 6000.0, args.candidates)}
        rates = []
        for n in (1, numba.config.NUMBA_NUM_THREADS):
            numba.set_num_threads(n)
            elapsed = best_time(lambda: simulate_batch(suspension, designs, mass, base, args.duration,
                                                       start=args.start), 3, clock=time.perf_counter)
            rates.append(args.candidates / elapsed)
        numba.set_num_threads(threads)
        batch.add_row(name, f"{rates[0]:.0f}", f"{rates[1]:.0f}", f"{rates[1] / rates[0]:.2f}")
    console.print(batch)


if __name__ == "__main__":
    main()
