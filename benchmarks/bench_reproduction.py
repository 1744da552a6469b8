"""Wall time of the study's reproduction: six optimisations from scratch (not a test).

Budget: under 60 s on a 2-core machine with a warm numba cache. The script first warms the
compiled kernels (one short simulation per model), then times each case and the whole
`platform_suspension.study.reproduce` call.

    python benchmarks/bench_reproduction.py [--seed N] [--repeat R]
"""

from __future__ import annotations

import argparse
import os
import time
from dataclasses import replace

BUDGET_S = 60.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0, help="optimiser seed")
    parser.add_argument("--repeat", type=int, default=1, help="timed repetitions of the whole reproduction")
    args = parser.parse_args()
    os.environ.setdefault("NUMBA_CACHE_DIR", os.path.join(os.path.dirname(__file__), "..", ".numba_cache"))

    import numba

    from platform_suspension.study import default_record, load_study, optimise_case, reproduce

    t0 = time.perf_counter()
    study = load_study()
    record = default_record()
    short = replace(study, integration_time_s=2.0)
    for unit in short.platform.units(short):  # compile (or load from the cache) every kernel once
        problem = short.platform.problem(short, unit, record)
        problem.evaluate(problem.midpoint[None, :])
    print(f"warm-up (record, imports, kernels): {time.perf_counter() - t0:.1f} s; "
          f"{os.cpu_count()} CPUs, numba threads {numba.get_num_threads()}")

    total = 0.0
    for case in study.cases:
        t = time.perf_counter()
        result = optimise_case(study, case.suspension, case.direction, record, seed=args.seed)
        dt = time.perf_counter() - t
        total += dt
        print(f"  {case.label:10s} {dt:6.2f} s  {result.nfev:5d} designs  {result.nit:3d} generations  "
              f"{1e3 * dt / result.nfev:.2f} ms/design")
    print(f"six optimisations: {total:.1f} s")

    for i in range(args.repeat):
        t = time.perf_counter()
        reproduce(seed=args.seed, compare=False)
        dt = time.perf_counter() - t
        verdict = "within" if dt < BUDGET_S else "OVER"
        print(f"reproduce() run {i + 1}: {dt:.1f} s wall ({verdict} the {BUDGET_S:g} s budget)")


if __name__ == "__main__":
    main()
