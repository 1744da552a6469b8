"""Speed of the 3-DOF plate simulation and of its reproduction (not a test).

Times, on the embedded cabin record and the study's 20 s window: one run of each suspension
type on the element scheme, a batch of one differential-evolution generation (40 candidates:
passive by the exact discretisation, the others by the scheme's numba threads over the
candidates), the SciPy reference against the compiled scheme on one second, and with
``--reproduce`` the plate's three joint optimisations from scratch and, in the same process, the
two-unit study's six: their ratio (target: at most 5) beside the ratio of the work the two
searches do (designs times dampers evaluated per design), which no kernel can beat at a plate
damper-step no cheaper than a unit's.

    python benchmarks/bench_plate.py [--seed N] [--reproduce]
"""

from __future__ import annotations

import argparse
import os
import time
from dataclasses import replace


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0, help="optimiser seed of --reproduce")
    parser.add_argument("--reproduce", action="store_true", help="also time the plate reproduction (minutes)")
    args = parser.parse_args()
    os.environ.setdefault("NUMBA_CACHE_DIR", os.path.join(os.path.dirname(__file__), "..", ".numba_cache"))

    import numba
    import numpy as np

    from platform_suspension.errors import SimulationError
    from platform_suspension.simulation.plate import simulate_plate, simulate_plate_batch
    from platform_suspension.simulation.reference_plate import simulate_plate_reference
    from platform_suspension.study import default_record, load_study

    t0 = time.perf_counter()
    d = load_study("plate-3dof")
    record = default_record()
    templates = {unit.suspension: d.platform.template(d, unit) for unit in d.platform.units(d)}
    for template in templates.values():  # compile (or load from the cache) every kernel once
        simulate_plate(template, record, 0.5, start=d.window_start_s)
        simulate_plate_batch(template, {k: [v] for k, v in template.design().items()}, record, 0.5,
                             start=d.window_start_s)
    print(f"warm-up (record, imports, kernels): {time.perf_counter() - t0:.1f} s; "
          f"{os.cpu_count()} CPUs, numba threads {numba.get_num_threads()}")

    for name, template in templates.items():
        t = time.perf_counter()
        run = simulate_plate(template, record, d.integration_time_s, start=d.window_start_s)
        single = time.perf_counter() - t
        designs = {k: np.full(40, v) for k, v in template.design().items()}
        t = time.perf_counter()
        simulate_plate_batch(template, designs, record, d.integration_time_s, start=d.window_start_s)
        batch = time.perf_counter() - t
        t = time.perf_counter()
        try:
            # 50 evaluations per sample: the passive reference needs fewer; a sliding on-off law
            # exhausts the default 2,000 only after minutes.
            simulate_plate_reference(template, record, 1.0, start=d.window_start_s, max_evaluations_per_sample=50)
        except SimulationError as exc:
            # Two dampers per axis with continuously evaluated on-off laws slide: the adaptive
            # solver cannot follow them (the compiled scheme's sub-step laws can).
            reference_text = f"SciPy reference: {exc}"
        else:
            reference = time.perf_counter() - t
            compiled = single * 1.0 / d.integration_time_s
            reference_text = (f"SciPy reference {reference:5.1f} s per simulated second, "
                              f"{reference / compiled:,.0f} x the compiled scheme")
        print(f"  {name:8s} substeps {run.substeps}: one {d.integration_time_s:g} s run {1e3 * single:7.1f} ms; "
              f"batch of 40 {batch:5.2f} s ({40 / batch:6.1f} designs/s); {reference_text}")
        # Against a unit run of the same model (the x unit's), per damper of the plate.
        from platform_suspension.simulation import simulate

        base_x = record.axis("x")
        simulate(template.x, 220.0, base_x, 0.5, start=d.window_start_s)
        unit_run = min(_cpu(lambda: simulate(template.x, 220.0, base_x, d.integration_time_s, start=d.window_start_s))
                       for _ in range(5))
        plate_run = min(_cpu(lambda: simulate_plate(template, record, d.integration_time_s, start=d.window_start_s))
                        for _ in range(3))
        dampers = len(template.geometry.dampers)
        print(f"  {name:8s} plate run {1e3 * plate_run:.1f} ms CPU = {plate_run / (dampers * unit_run):.2f} x "
              f"({dampers} dampers x a unit run of the same model, {1e3 * unit_run:.2f} ms) (target <= 1.25)")

    if args.reproduce:
        two_unit = load_study("two-unit")
        short = replace(two_unit, integration_time_s=2.0)
        for unit in short.platform.units(short):  # load the unit's kernels before its clock starts
            problem = short.platform.problem(short, unit, record)
            problem.evaluate(problem.midpoint[None, :])
        plate_s, plate_designs = _timed_study(d, args.seed)
        unit_s, unit_designs = _timed_study(two_unit, args.seed)
        dampers = len(templates["passive"].geometry.dampers)
        work = plate_designs * dampers / unit_designs
        print(f"plate ({d.name}): {plate_s:.1f} s wall, {plate_designs} designs of {dampers} dampers; "
              f"two-unit: {unit_s:.1f} s wall, {unit_designs} designs of 1 damper")
        print(f"plate / two-unit: {plate_s / unit_s:.1f} x the time (target at most 5), "
              f"{work:.1f} x the damper evaluations (designs x dampers), so a plate damper evaluation "
              f"costs {plate_s / unit_s / work:.2f} x a unit's")


def _cpu(fn) -> float:
    t = time.process_time()
    fn()
    return time.process_time() - t


def _timed_study(study, seed):
    """Wall time [s] of a study's optimisations from scratch, and the designs they evaluated."""
    from platform_suspension.study import run_study

    t = time.perf_counter()
    result = run_study(study, seed=seed, compare=False)
    elapsed = time.perf_counter() - t
    # A plate case is one joint search over x and y, reported in both directions: count x.
    joint = study.platform_name == "plate-3dof"
    return elapsed, sum(c.optimization.nfev for c in result.cases if not joint or c.direction == "x")

if __name__ == "__main__":
    main()
