"""One-line warnings of a finished study, each saying what the user can do.

* What its file may not mean as written (:attr:`StudyDefinition.warnings`: a suspension named
  in some of the study's directions only, with the nearest name given there).
* An optimum on the bound of its search interval: the interval, not the trade-off, decided
  it; widen it (``--interval SUSPENSION.VARIABLE=LO:HI`` on ``reproduce`` and ``study run``,
  or the ``[suspensions.NAME.DIRECTION]`` key of the study file).
* A semi-active (skyhook) or MR case with a higher weighted acceleration than passive in the
  same direction: for an MR damper its size (force range) does not suit the platform
  (``platform-suspension damper sizing``); for a skyhook its interval.
* An MR command interval reaching above the command range its damper set was identified over:
  the model extrapolates there (one warning per case, not one per candidate design).
* A high-pass that removed more than 20 % of the floor's weighted vibration over the window
  (:class:`~platform_suspension.simulation.floor.FloorReference`).
* Where a high-pass is set, an optimum whose undamped natural frequency is below twice the
  cut-off: its resonance lies in or near the removed band, so the result does not represent
  the design on the record (:func:`low_natural_frequency_warning`).
* An optimum with a higher weighted acceleration than the floor's own (a rigid mount), whatever
  its improvement over passive (:func:`worse_than_rigid_warning`).
* No design of the intervals within the stroke: the least infeasible is reported
  (:func:`stroke_warning`); a platform file's optimum that reaches its end stops.
"""

from __future__ import annotations

import warnings

from ..models import CommandRangeWarning, command_range_notices_silenced
from .platforms import MR_MODELS
from .platforms.base import unit_template

#: What a user can do about an optimum on a bound.
_WIDEN = ("widen the interval: --interval {s}.{v}=LO:HI (reproduce, study run) or {v} = [lo, hi] in "
          "[suspensions.{s}.{d}] of a study file")


def bound_warnings(case, widen: str = _WIDEN) -> list[str]:
    """Warnings for the variables of `case` whose optimum lies on a bound.

    Parameters
    ----------
    case : CaseResult or FleetOptimum
        An optimum: its ``suspension``, ``direction`` and ``optimization`` (OptimizationResult).
    widen : str, optional
        What to do, formatted with ``s`` (suspension), ``v`` (variable) and ``d`` (direction);
        default the options of ``reproduce`` and ``study run``.
    """
    opt = case.optimization
    out = []
    for name, x, lo, hi, unit in zip(opt.variables, opt.x, opt.lower, opt.upper, opt.units):
        if name not in opt.at_bound:
            continue
        side = "lower" if x - lo <= hi - x else "upper"
        unit = f" {unit}" if unit else ""
        out.append(f"{case.suspension} {case.direction}: optimum {name} = {x:.4g}{unit} on the {side} bound of its "
                   f"search interval [{lo:g}, {hi:g}]{unit}, so the interval decided it; "
                   + widen.format(s=case.suspension, v=name, d=case.direction).replace(
                       f".{case.direction}]", "]" if "." in name else f".{case.direction}]")
                   + (" (beyond the damper's identified command range the model extrapolates: a larger damper "
                      "may serve better, see `platform-suspension damper sizing`)"
                      if name == "command" and side == "upper" else ""))
    return out


def command_range_warning(case) -> str | None:
    """A warning when an MR case's command interval (a SuspensionCase of a study) reaches above
    the command range of its damper set, else None."""
    if case.model not in MR_MODELS:
        return None
    interval = next((v for v in case.variables if v.name == "command"), None)
    if interval is None:
        return None
    with command_range_notices_silenced():  # the template's own notice: this one replaces it
        pset = unit_template(case).parameter_set
    lo, hi = pset.command_range
    if not interval.upper > hi:
        return None
    excess = interval.upper - hi
    unit = pset.command_unit
    return (f"{case.suspension} {case.direction}: command interval [{interval.lower:g}, {interval.upper:g}] {unit} "
            f"reaches {excess:g} {unit} ({100 * excess / hi:.1f} %) above the range {lo:g}-{hi:g} {unit} parameter set "
            f"{pset.name!r} was identified over, where the model extrapolates; keep command within it "
            f"([suspensions.{case.suspension}.{case.direction}] of the study file, or --interval), or identify "
            f"the damper at higher commands (`platform-suspension damper identify`)")


def warn_command_ranges(cases) -> None:
    """Issue :func:`command_range_warning` of each case as a CommandRangeWarning (before a search
    whose candidates are then evaluated with the notices silenced)."""
    for case in cases:
        text = command_range_warning(case)
        if text:
            warnings.warn(text, CommandRangeWarning, stacklevel=3)


def worse_than_passive_warning(case, passive) -> str | None:
    """A warning when a semi-active or MR `case` is worse (higher a_w) than `passive`, else None."""
    if case.model == "passive" or passive is None or case.improvement_percent is None:
        return None
    if case.improvement_percent >= 0.0:
        return None
    text = (f"{case.suspension} {case.direction}: worse than {passive.suspension} (a_w "
            f"{case.weighted_rms_acceleration_m_s2:.4g} vs {passive.weighted_rms_acceleration_m_s2:.4g} m/s^2, "
            f"{case.improvement_percent:+.1f} %); ")
    if case.model in MR_MODELS:
        return text + ("the damper's force range does not suit this platform: choose another damper size "
                       "(`platform-suspension damper sizing`, then force_scale or parameter_set in "
                       f"[suspensions.{case.suspension}.{case.direction}])")
    return text + ("widen its intervals: --interval " f"{case.suspension}.VARIABLE=LO:HI or the study file's "
                   f"[suspensions.{case.suspension}.{case.direction}]")


def low_natural_frequency_warning(label: str, natural_frequency_hz, highpass_hz: float) -> str | None:
    """A warning when a high-pass is set and the design's natural frequency is below twice it, else None.

    Parameters
    ----------
    label : str
        The case (``"passive x"``).
    natural_frequency_hz : float or None
        Undamped natural frequency of the design [Hz].
    highpass_hz : float
        Cut-off of the band removed from the record [Hz]; 0: none removed, no warning.
    """
    if not highpass_hz or natural_frequency_hz is None or natural_frequency_hz >= 2.0 * highpass_hz:
        return None
    return (f"{label}: not representative: its undamped natural frequency f_n = {natural_frequency_hz:.3g} Hz is "
            f"below twice the {highpass_hz:g} Hz high-pass ({2.0 * highpass_hz:g} Hz), so the band removed from the "
            f"record holds its resonance; run it with --highpass 0 (or [excitation].highpass_hz = 0: only the "
            f"mean and linear trend removed)")


def worse_than_rigid_warning(case) -> str | None:
    """A warning when a case's a_w is above the floor's own (a rigid mount), else None."""
    floor = getattr(case, "floor", None)
    if floor is None:
        return None
    rigid = float(floor.weighted_rms_acceleration_m_s2)
    if not case.weighted_rms_acceleration_m_s2 > rigid:
        return None
    return (f"{case.suspension} {case.direction}: worse than a rigid mount: a_w "
            f"{case.weighted_rms_acceleration_m_s2:.4g} m/s^2 is above the floor's own {rigid:.4g} m/s^2 "
            f"({floor.weighting}, axis {floor.axis}), whatever its improvement over passive; the platform amplifies "
            f"the floor's vibration: give it a stiffer or better damped interval, or mount it rigidly")


def stroke_warning(case) -> str | None:
    """A warning when a case's optimum exceeds half its stroke: no design of the intervals was
    within it, and the least infeasible one is reported; else None."""
    if case.within_stroke is not False:
        return None
    return (f"{case.suspension} {case.direction}: no design of the intervals keeps the peak travel within half the "
            f"stroke ({0.5 * case.stroke_m:.4g} m of {case.stroke_m:.4g} m); the least infeasible is reported, "
            f"peak {case.peak_relative_displacement_m:.4g} m: widen the intervals (stiffer, more damping) or give a "
            f"longer stroke")


def end_stop_warning(case) -> str | None:
    """A warning when a platform file's optimum reaches its end-stop elements (contacts > 0), else None."""
    elements = dict(getattr(case, "extra", {}) or {}).get("elements") or {}
    hits = {name: e["contacts"] for name, e in elements.items() if e.get("contacts")}
    if not hits:
        return None
    listed = ", ".join(f"{name} {n} contact{'s' if n != 1 else ''}" for name, n in hits.items())
    return (f"{case.suspension} {case.direction}: the optimum reaches its end stops ({listed} over the window); "
            f"its metrics include the impacts: give a stroke ([platform] stroke_m) or a wider gap")


def stroke_notes(study) -> list[str]:
    """A note for each direction of a study that gives no stroke (a platform that takes one)."""
    from .platforms import FilePlatform

    if isinstance(study.platform, FilePlatform):
        if study.platform.stroke_m is None:
            return [f"no stroke given ([platform] stroke_m): the optimum's travel on output "
                    f"{study.platform.output!r} is not limited"]
        return []
    if not study.platform.unit_per_direction:
        return []
    return [f"no stroke given for direction {d} ([directions.{d}] stroke_m): the optimum's travel is not limited"
            for d in dict.fromkeys(c.direction for c in study.cases) if study.directions[d].stroke_m is None]


def study_warnings(study, cases, floors) -> list[str]:
    """All warnings of a study's cases and its floor references, in table order.

    Parameters
    ----------
    study : StudyDefinition
    cases : sequence of CaseResult
        Improvements already computed.
    floors : mapping of str to FloorReference
        Per direction.
    """
    out = list(study.warnings)
    for direction, floor in floors.items():
        text = floor.warning(f"direction {direction}")
        if text:
            out.append(text)
    for case in study.cases:
        text = command_range_warning(case)
        if text:
            out.append(text)
    by_key = {(c.suspension, c.direction): c for c in cases}
    for c in cases:
        out.extend(bound_warnings(c))
        passive = None
        if c.model != "passive":
            refs = [p for p in cases if p.direction == c.direction and p.model == "passive"]
            named = by_key.get(("passive", c.direction))
            passive = named if named is not None else (refs[0] if refs else None)
        for text in (worse_than_passive_warning(c, passive), worse_than_rigid_warning(c), stroke_warning(c),
                     low_natural_frequency_warning(f"{c.suspension} {c.direction}", c.natural_frequency_hz,
                                                   study.highpass_hz),
                     end_stop_warning(c)):
            if text:
                out.append(text)
    return out
