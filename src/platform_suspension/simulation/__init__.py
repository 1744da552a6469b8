"""Simulation of platform units: compiled fixed-step integration of every suspension model.

:func:`simulate` (one design, full histories), :func:`simulate_batch` (many candidates in
parallel, metrics only), :func:`stroke_response` (a damper driven through an imposed
stroke). ``integrator`` is the compiled scheme of the 1-DOF unit (``unit_kernels``), ``laws``
how it calls the damper models, ``reference`` an independent SciPy implementation for tests
and benchmarks. Platforms as data (``structure``: a platform file, the 3-DOF plate of
``plate``) run on the element scheme (``scheme``, ``structure_run``, ``linear``).

The engine and its compiled kernels load on first use of its names, so that a process can
load one platform's kernels alone (:mod:`.precompile` compiles the platforms in parallel).
"""

from .results import BatchMetrics, SimulationMetrics, SimulationResult, StrokeResponse

_ENGINE_NAMES = ("INTEGRATION_RATE", "default_substeps", "simulate", "simulate_batch", "stroke_response")


def __getattr__(name):
    if name in _ENGINE_NAMES:
        from . import engine

        return getattr(engine, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "BatchMetrics",
    "INTEGRATION_RATE",
    "SimulationMetrics",
    "SimulationResult",
    "StrokeResponse",
    "default_substeps",
    "simulate",
    "simulate_batch",
    "stroke_response",
]
