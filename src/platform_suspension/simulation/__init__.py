"""Simulation of platforms: one compiled element scheme for every platform and damper test.

:func:`simulate` (one unit design, full histories), :func:`simulate_batch` (many candidates
in parallel, metrics only), :func:`stroke_response` (a damper driven through an imposed
stroke): the unit as a platform of one coordinate (:func:`.engine.unit_structure`), the 3-DOF
plate as one of three (:func:`.plate.plate_structure`), any platform file as read, all on the
element scheme (``scheme`` with ``element_laws``; ``structure`` a platform as data,
``structure_run`` its arrays, runs and batches, ``linear`` the exact discretisation of an
all-linear design); ``reference`` and ``reference_plate`` independent SciPy implementations for
tests and benchmarks.

The engine loads on first use of its names, so that importing the package compiles nothing.
"""

from .results import BatchMetrics, SimulationMetrics, SimulationResult, StrokeResponse

from .._lazy import lazy_names

__getattr__ = lazy_names(__name__, globals(), {
    "engine": ("INTEGRATION_RATE", "default_substeps", "simulate", "simulate_batch", "stroke_response")})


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
