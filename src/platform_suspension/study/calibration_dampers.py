"""Calibration of the MR dampers' force size to the study (SPEC 3).

Each MR damper set gets one force-size factor, found by a root search on the improvement
of the optimised MR suspension over the optimised passive one (each step a full seeded
optimisation of the MR case), and is stored as a calibrated set file in ``models/data``
that derives from the published (Bouc-Wen) or assumed (LuGre) set. A command anyone can
rerun: ``platform-suspension calibrate dampers``.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field
from typing import Mapping

from ..errors import InputError
from .definition import StudyDefinition, load_study
from .results import excitation_summary

#: Command line that produces the calibration (recorded with it).
DAMPERS_COMMAND = "platform-suspension calibrate dampers"
#: Target tolerance of SPEC 3 [percentage points].
IMPROVEMENT_TOLERANCE_POINTS = 2.0

#: Parent set and name of the calibrated set of each direction's MR damper.
PARENT_SETS = {"x": "spencer_1997_sd1000", "y": "lord_rd1097_lugre_assumed"}
CALIBRATED_SETS = {"x": "spencer_1997_sd1000_calibrated", "y": "lord_rd1097_lugre_calibrated"}
#: Force-size scan of the root search: first factor and growth per step. The search takes the
#: smallest factor that reaches the target: the improvement first rises with the damper's
#: size (more force for the same command), then falls once the damper is so strong that the
#: optimum trades comfort for travel.
FORCE_SCALE_SCAN = {"x": (0.01, 2.0), "y": (0.125, 2.0)}
FORCE_SCALE_SCAN_STEPS = 12
#: Root search stops when the improvement is this close to the target [percentage points],
#: or when the bracket is narrower than this ratio.
IMPROVEMENT_SEARCH_TOL = 0.2
FORCE_SCALE_RTOL = 0.005
FORCE_SCALE_MAX_ITERATIONS = 12


@dataclass(frozen=True)
class DamperCalibration:
    """Result of :func:`calibrate_damper`.

    Attributes
    ----------
    direction : str
        ``"x"`` (Bouc-Wen) or ``"y"`` (LuGre).
    set_name : str
        Name of the calibrated set.
    parent : str
        The set it derives from.
    force_scale : float
        The force-size factor found [-].
    improvement_percent : float
        Improvement of the optimised MR suspension over the optimised passive one with it [%].
    target_percent : float
        The paper's improvement [%].
    optimum : Mapping[str, float]
        The MR optimum (k, command) at that factor.
    record : Mapping
        The ``[calibration]`` table written with the set.
    """

    direction: str
    set_name: str
    parent: str
    force_scale: float
    improvement_percent: float
    target_percent: float
    optimum: Mapping
    record: Mapping = field(repr=False)


def mr_improvement(study: StudyDefinition, record, direction: str, force_scale: float, *, parameter_set=None,
                   seed: int = 0, passive=None):
    """Improvement over passive of the MR suspension optimised with a given force-size factor.

    Parameters
    ----------
    study : StudyDefinition
    record : Record
        Excitation.
    direction : str
        ``"x"`` or ``"y"``.
    force_scale : float
        Force-size factor applied to `parameter_set` [-].
    parameter_set : str, path or DamperParameterSet, optional
        Default the direction's parent set (:data:`PARENT_SETS`).
    seed : int, default 0
        Optimiser seed (of both optimisations).
    passive : OptimizationResult, optional
        The optimised passive case of the direction (computed if omitted).

    Returns
    -------
    improvement : float
        ``100 (1 - a_w,MR / a_w,passive)`` [%].
    mr : OptimizationResult
    passive : OptimizationResult
    """
    from .driver import optimise_case

    if passive is None:
        passive = optimise_case(study, "passive", direction, record, seed=seed)
    pset = PARENT_SETS[direction] if parameter_set is None else parameter_set
    case = dataclasses.replace(study.case("mr", direction), parameter_set=pset, force_scale=force_scale)
    mr = optimise_case(study.with_case(case), "mr", direction, record, seed=seed)
    improvement = 100.0 * (1.0 - mr.objectives["f_acc"] / passive.objectives["f_acc"])
    return improvement, mr, passive


def calibrate_damper(direction: str, *, study: StudyDefinition | None = None, record=None, seed: int = 0,
                     progress=None) -> DamperCalibration:
    """Force-size factor of a direction's MR damper that reproduces the paper's MR improvement.

    A geometric scan from :data:`FORCE_SCALE_SCAN` brackets the smallest factor whose
    optimised MR suspension improves on the optimised passive one by the paper's figure
    (27.1 % in x, 25.6 % in y); an Illinois (regula falsi) search on the log factor then
    narrows it to :data:`IMPROVEMENT_SEARCH_TOL`. Every step is a full seeded optimisation of
    the MR case (Eq. 27) on the record.

    Parameters
    ----------
    direction : str
        ``"x"`` (Bouc-Wen, Spencer et al. 1997) or ``"y"`` (LuGre, assumed RD-1097-01 set).
    study : StudyDefinition, optional
        Default the packaged study.
    record : Record, optional
        Excitation; default the embedded record.
    seed : int, default 0
        Optimiser seed.
    progress : callable, optional
        ``progress(message)`` called once per optimisation.

    Returns
    -------
    DamperCalibration
    """
    from .driver import default_record

    say = progress or (lambda message: None)
    study = load_study() if study is None else study
    if direction not in PARENT_SETS:
        raise InputError(f"unknown direction {direction!r}; calibrate x or y")
    record = default_record() if record is None else record
    target = study.paper_value("mr", direction, "improvement_percent")
    if target is None:
        raise InputError(f"{study.path}: no [paper.mr.{direction}] improvement_percent to calibrate against; add it")
    target = float(target)
    started = time.perf_counter()
    cache: dict[float, tuple[float, object]] = {}
    passive = None

    def improvement(scale: float) -> float:
        nonlocal passive
        if scale not in cache:
            value, mr, passive = mr_improvement(study, record, direction, scale, seed=seed, passive=passive)
            cache[scale] = (value, mr)
            say(f"{direction}: force scale {scale:.5g} -> improvement {value:.2f} % "
                f"(k = {mr.x[0]:.1f} N/m, command = {mr.x[1]:.3g})")
        return cache[scale][0] - target

    first, growth = FORCE_SCALE_SCAN[direction]
    lo = first
    g_lo = improvement(lo)
    if g_lo >= 0:
        raise InputError(f"{direction}: the smallest scanned force scale {lo:g} already exceeds the target "
                         f"improvement; lower FORCE_SCALE_SCAN")
    hi = g_hi = None
    for _ in range(FORCE_SCALE_SCAN_STEPS):
        scale = lo * growth
        g = improvement(scale)
        if g >= 0:
            hi, g_hi = scale, g
            break
        lo, g_lo = scale, g
    if hi is None:
        best = max(v for v, _ in cache.values())
        raise InputError(f"{direction}: no force scale up to {lo:g} reaches {target:g} % (best {best:.1f} %); "
                         f"the damper set cannot reproduce the study's improvement")

    # Illinois regula falsi on log(scale).
    a, fa, b, fb = math.log(lo), g_lo, math.log(hi), g_hi
    best = hi if abs(g_hi) < abs(g_lo) else lo
    side = 0
    for _ in range(FORCE_SCALE_MAX_ITERATIONS):
        if abs(cache[best][0] - target) <= IMPROVEMENT_SEARCH_TOL or b - a < math.log1p(FORCE_SCALE_RTOL):
            break
        c = b - fb * (b - a) / (fb - fa)
        scale = float(math.exp(c))
        fc = improvement(scale)
        if abs(fc) < abs(cache[best][0] - target):
            best = scale
        if fc * fb > 0:
            b, fb = c, fc
            if side == -1:
                fa *= 0.5
            side = -1
        else:
            a, fa = c, fc
            if side == 1:
                fb *= 0.5
            side = 1

    value, mr = cache[best]
    history = sorted((s, v) for s, (v, _) in cache.items())
    optimum = mr.parameters
    record_table = {
        "command": DAMPERS_COMMAND,
        "direction": direction,
        "target": f"{target:g} % improvement of the optimised MR suspension over the optimised passive one "
                  f"(weighted RMS acceleration, direction {direction})",
        "source": study.paper.get("citation", study.citation),
        "target_improvement_percent": target,
        "tolerance_points": IMPROVEMENT_TOLERANCE_POINTS,
        "achieved_improvement_percent": value,
        "passive_weighted_rms_acceleration_m_s2": passive.objectives["f_acc"],
        "mr_weighted_rms_acceleration_m_s2": mr.objectives["f_acc"],
        "mr_optimum_k": optimum["k"],
        "mr_optimum_command": optimum["command"],
        "rule": "smallest force scale whose optimised MR suspension reaches the target (geometric scan, "
                "then Illinois regula falsi on log force scale)",
        "scan_start": first,
        "scan_growth": growth,
        "search_tolerance_points": IMPROVEMENT_SEARCH_TOL,
        "search_scale_rtol": FORCE_SCALE_RTOL,
        "optimiser_seed": int(seed),
        "optimiser": f"differential evolution, population {study.algorithm.population_size} per variable, "
                     f"max {study.termination.max_generations} generations, tol {study.termination.tol:g}, "
                     f"polish {study.algorithm.polish}",
        "intervals_k": [v.lower for v in study.case("mr", direction).variables if v.name == "k"]
                       + [v.upper for v in study.case("mr", direction).variables if v.name == "k"],
        "intervals_command": [v.lower for v in study.case("mr", direction).variables if v.name == "command"]
                             + [v.upper for v in study.case("mr", direction).variables if v.name == "command"],
        "integration_time_s": study.integration_time_s,
        "weight": study.weight,
        "excitation_name": excitation_summary(record)["name"],
        "excitation_status": str(record.metadata.get("status", "measured")),
        "evaluated_scales": [s for s, _ in history],
        "evaluated_improvements_percent": [v for _, v in history],
        "optimisations": len(cache),
        "elapsed_s": round(time.perf_counter() - started, 1),
    }
    if excitation_summary(record)["seed"] is not None:
        record_table["excitation_seed"] = excitation_summary(record)["seed"]
    return DamperCalibration(direction=direction, set_name=CALIBRATED_SETS[direction], parent=PARENT_SETS[direction],
                             force_scale=float(best), improvement_percent=float(value), target_percent=target,
                             optimum=optimum, record=record_table)


def damper_set_text(calibration: DamperCalibration) -> str:
    """The TOML text of a calibrated damper set (format of ``models/parameter_sets``)."""
    parent = calibration.parent
    lines = [
        f"# Calibrated force size of the {parent} set for the study's MR case in {calibration.direction}.",
        f"# Written by `{DAMPERS_COMMAND}`; rerun it to reproduce. The parent set's hysteresis shape is kept:",
        "# every force coefficient is multiplied by force_scale.",
        "",
        f"name = {toml_literal(calibration.set_name)}",
        'status = "calibrated"',
        f"derived_from = {toml_literal(parent)}",
        f"force_scale = {toml_literal(calibration.force_scale)}",
        "notes = " + toml_literal(
            f"Force-size factor fitted so that the optimised MR suspension improves on the optimised passive one by "
            f"{calibration.improvement_percent:.2f} % (the study: {calibration.target_percent:g} %) on the default "
            f"excitation; the parent's values stay usable under its own name."),
        "",
        "[calibration]",
    ]
    for key, value in calibration.record.items():
        lines.append(f"{key} = {toml_literal(value)}")
    return "\n".join(lines) + "\n"


def write_damper_set(calibration: DamperCalibration, path=None) -> str:
    """Write the calibrated set into ``models/data`` (atomically); return the path."""
    from .._io import write_text_atomic
    from ..models import DATA_DIR

    target = DATA_DIR / f"{calibration.set_name}.toml" if path is None else path
    write_text_atomic(target, damper_set_text(calibration))
    return str(target)


def toml_literal(value) -> str:
    """A TOML literal of a string, bool, number or (nested) list of them."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise InputError(f"cannot store the non-finite value {value!r} in a parameter file")
        return repr(value)
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_literal(v) for v in value) + "]"
    raise InputError(f"cannot store a {type(value).__name__} in a parameter file")
