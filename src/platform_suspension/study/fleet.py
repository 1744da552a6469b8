"""Many records: one design through a fleet of records, and one design for the whole fleet.

:func:`evaluate_fleet` runs every record of a folder (or a glob pattern) through one design of
a two-unit study's suspension and returns, per record and direction, the platform's weighted
RMS acceleration a_w (Eq. 28) and RMS travel (Eq. 29) with the floor's a_w over the same
window after the same high-pass (the rigid-mount reference). A record that cannot be read or
evaluated is reported by name and skipped (or stops the run, ``strict=True``); the others'
results are kept. :func:`optimise_fleet` finds one design for the whole fleet: Eq. 27 on the
fleet's aggregated metrics (mean, worst or 95th percentile over the records), nominal at the
interval midpoints, and flags its variables on a bound as a study's optimisation does. Both
warn of each record whose high-pass removed a large share of the floor's weighted vibration.

Records are read one at a time (a fleet need not fit in memory for an evaluation); the work
runs on a scheduler (:mod:`.scheduler`), bit-identical whatever it is.
"""

from __future__ import annotations

import os
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Mapping, Sequence

import numpy as np

from ..errors import InputError, SimulationError, in_context
from ..excitation.loaders import record_files
from .platforms import TwoUnitPlatform
from .platforms.base import STROKE_CONSTRAINT, check_window, stroke_constraint
from ..simulation.floor import floor_reference
from .scheduler import LocalScheduler, ScheduledEvaluation, UnitTask, evaluate_block, split
from .warnings import bound_warnings, warn_command_ranges

#: How the records' metrics are combined into the fleet's.
AGGREGATES = ("mean", "max", "p95")
#: Errors that make a record skipped rather than the run stopped.
RECORD_ERRORS = (InputError, SimulationError, OSError, ValueError)
#: What a user can do about a fleet optimum on a bound (see :func:`.warnings.bound_warnings`).
FLEET_WIDEN = ("widen the interval: --interval {v}=LO:HI (fleet optimise) or {v} = [lo, hi] in "
               "[suspensions.{s}.{d}] of the study file (--study)")
#: Keys of a row, in order (the JSON's and the table's columns).
ROW_KEYS = ("record", "direction", "weighted_rms_acceleration_m_s2", "rms_relative_displacement_m",
            "floor_weighted_rms_acceleration_m_s2", "window_start_s", "window_duration_s", "highpass_hz",
            "peak_relative_displacement_m")


def aggregate(values: np.ndarray, how: str, axis: int = 0) -> np.ndarray:
    """Combine per-record metrics: ``mean``, ``max`` (the worst) or ``p95`` (95th percentile, linear)."""
    if how == "mean":
        return np.mean(values, axis=axis)
    if how == "max":
        return np.max(values, axis=axis)
    if how == "p95":
        return np.percentile(values, 95.0, axis=axis)
    raise InputError(f"unknown aggregate {how!r}; choose {', '.join(AGGREGATES)}")


def record_window(record, start_s: float | None, duration_s: float | None) -> tuple[float, float]:
    """The window of a record: ``default_window(record)`` unless `start_s` / `duration_s` are given."""
    from ..excitation import default_window

    d_start, d_duration = default_window(record)
    if start_s is None and duration_s is None:
        return float(d_start), float(d_duration)
    start = d_start if start_s is None else float(start_s)
    total = record.n_samples / record.fs
    duration = (total - start) if duration_s is None else float(duration_s)
    return float(start), float(duration)


def check_two_unit(study) -> None:
    """A fleet runs the per-direction units of a two-unit study: a one-line error for another."""
    if not study.platform.unit_per_direction:
        raise InputError(f"a fleet runs the units of a two-unit study; {study.name!r} is a {study.platform_name} "
                         "study; give a two-unit study with --study")


def fleet_case(study, suspension: str, direction: str, params: Mapping[str, float] | None = None):
    """The study's case, checked against the design `params` (every design variable, no other)."""
    check_two_unit(study)
    case = study.case(suspension, direction)
    if params is not None:
        names = [v.name for v in case.variables]
        unknown = [n for n in params if n not in names]
        if unknown:
            raise InputError(f"--param {unknown[0]} does not apply to {suspension} {direction}; it takes {', '.join(names)}")
        missing = [n for n in names if n not in params]
        if missing:
            raise InputError(f"{suspension} needs {', '.join('--param ' + m + '=...' for m in missing)}")
    return case


@dataclass(frozen=True)
class FleetRow:
    """One record in one direction (see :data:`ROW_KEYS`; metrics in m/s^2 and m, windows in s, Hz)."""

    record: str
    direction: str
    weighted_rms_acceleration_m_s2: float
    rms_relative_displacement_m: float
    floor_weighted_rms_acceleration_m_s2: float
    window_start_s: float
    window_duration_s: float
    highpass_hz: float
    peak_relative_displacement_m: float | None = None

    def to_dict(self) -> dict:
        return {k: getattr(self, k) for k in ROW_KEYS}


def rows_frame(rows: Sequence[FleetRow]):
    """pandas DataFrame of rows, columns :data:`ROW_KEYS`."""
    from .._io import import_pandas

    pd = import_pandas()
    return pd.DataFrame([r.to_dict() for r in rows], columns=list(ROW_KEYS))


def summary(rows: Sequence[FleetRow]) -> dict:
    """Per direction: mean, worst and 95th percentile of a_w, travel and the floor's a_w."""
    out: dict = {}
    for d in sorted({r.direction for r in rows}):
        sel = [r for r in rows if r.direction == d]
        stats = {}
        for key in ("weighted_rms_acceleration_m_s2", "rms_relative_displacement_m",
                    "floor_weighted_rms_acceleration_m_s2"):
            v = np.array([getattr(r, key) for r in sel])
            stats[key] = {"mean": float(np.mean(v)), "max": float(np.max(v)), "p95": float(np.percentile(v, 95.0))}
        out[d] = {"records": len(sel), **stats}
    return out


@dataclass(frozen=True)
class FleetEvaluation:
    """One design through many records.

    Attributes
    ----------
    suspension : str
    parameters : Mapping[str, float]
        The design.
    rows : tuple of FleetRow
        Per record (file order) and direction.
    skipped : tuple of (str, str)
        ``(record, error)`` of each record not evaluated.
    warnings : tuple of str
        Per record and direction, where the high-pass removed a large share of the floor's
        weighted vibration (:meth:`~platform_suspension.simulation.floor.FloorReference.warning`).
    sources : tuple of Mapping
        Where each evaluated record came from
        (:func:`~platform_suspension.excitation.record_provenance`), in file order.
    """

    suspension: str
    parameters: Mapping[str, float]
    rows: tuple[FleetRow, ...]
    skipped: tuple[tuple[str, str], ...] = ()
    warnings: tuple[str, ...] = ()
    sources: tuple[Mapping, ...] = field(default=(), repr=False)

    def summary(self) -> dict:
        return summary(self.rows)

    def to_dict(self) -> dict:
        return {"suspension": self.suspension, "parameters": dict(self.parameters),
                "rows": [r.to_dict() for r in self.rows],
                "skipped": [{"record": n, "error": e} for n, e in self.skipped],
                "summary": self.summary(), "warnings": list(self.warnings)}

    def to_pandas(self):
        return rows_frame(self.rows)


def _record_error(label: str, exc: Exception) -> str:
    """`exc` of the record file `label` as "record LABEL: problem; fix", naming the record once."""
    return str(in_context(f"record {label}", exc, subject=label))


def _without_name(label: str, exc: Exception) -> str:
    """`exc`'s message without a leading quoted `label` (a skipped record is listed by name)."""
    message, quoted = str(exc), f"{label!r}: "
    return message[len(quoted):] if message.startswith(quoted) else message


def load_record(path: Path, fs=None, units=None, columns=None):
    from .. import excitation

    return excitation.load(path, fs=fs, units=units, columns=columns)


def record_units(study, record, directions, highpass_hz, start_s, duration_s, case_of, label):
    """Per direction: (base motion, UnitTask, row stub with the floor's a_w, floor reference) of one record.

    The floor reference (:func:`~platform_suspension.simulation.floor.floor_reference`) is the
    floor's weighted RMS acceleration over the window after the same high-pass, with the share
    of the floor's weighted vibration the high-pass removed.
    """
    platform = TwoUnitPlatform()
    start, duration = record_window(record, start_s, duration_s)
    hp = float(record.highpass_hz if highpass_hz is None else highpass_hz)
    out = []
    for d in directions:
        direction = study.directions[d]
        axis = direction.record_axis
        base = record.axis(axis, highpass_hz=hp)
        check_window(base.duration_s, base.fs, start, duration, f"{axis} axis of {label}")
        floor = floor_reference(record, axis, start, duration, hp, study.weighting)
        task = UnitTask(case_of(d), platform.k_factor(study, d), direction.mass_kg, duration, start, study.weighting)
        out.append((base, task, dict(record=label, direction=d,
                                     floor_weighted_rms_acceleration_m_s2=floor.weighted_rms_acceleration_m_s2,
                                     window_start_s=start, window_duration_s=duration, highpass_hz=hp), floor))
    return out


def floor_warnings(units, label: str) -> list[str]:
    """The high-pass warnings of a record's :func:`record_units` (one per direction where it removed much)."""
    texts = (floor.warning(f"{label}, direction {stub['direction']}") for _, _, stub, floor in units)
    return [t for t in texts if t]


def stream_fleet(files: Sequence[Path], study, directions: Sequence[str], cases: Mapping, X, *, fs=None,
                 units=None, columns=None, highpass_hz=None, start_s=None, duration_s=None, strict: bool = False,
                 scheduler=None, progress=None, skipped: list | None = None, warnings: list | None = None,
                 sources: list | None = None):
    """Evaluate the designs `X` on every record, reading one record at a time; yield in file order.

    Each record is read, its base motions are shared with the scheduler and its tasks
    submitted; at most ``2 n_workers`` records are in flight, so a fleet need not fit in memory.

    Parameters
    ----------
    files : sequence of Path
    study : StudyDefinition
    directions : sequence of str
    cases : mapping
        ``{direction: SuspensionCase}``.
    X : array_like
        Designs, shape (n, n_var), columns in the order of each case's variables.
    fs, units, columns, highpass_hz, start_s, duration_s, strict, scheduler, progress :
        As :func:`evaluate_fleet`.
    skipped : list, optional
        Receives ``(record, error)`` of every record skipped.
    warnings : list, optional
        Receives the high-pass warnings (:func:`floor_warnings`) of every record evaluated.
    sources : list, optional
        Receives :func:`~platform_suspension.excitation.record_provenance` of every record evaluated.

    Yields
    ------
    tuple
        ``(record, [(row stub, F)])`` per record evaluated, F of shape (n, 2): (f_acc [m/s^2], f_disp [m]).
    """
    from ..excitation import record_provenance

    X = np.atleast_2d(np.asarray(X, dtype=float))
    scheduler = LocalScheduler() if scheduler is None else scheduler
    skipped = [] if skipped is None else skipped
    warnings = [] if warnings is None else warnings
    sources = [] if sources is None else sources
    in_flight: deque = deque()
    window = 2 * max(1, scheduler.n_workers)
    parts = split(X.shape[0], scheduler.blocks(X.shape[0]))
    done = 0

    def fail(label: str, exc: Exception) -> None:
        if strict:
            raise InputError(f"{_record_error(label, exc)}; fix or remove it, or drop --strict to skip it") from None
        skipped.append((label, _without_name(label, exc)))

    def tick(label: str) -> None:
        nonlocal done
        done += 1
        if progress is not None:
            progress(done, len(files), label)

    def collect():
        label, items, notes, source = in_flight.popleft()
        try:
            values = [(stub, np.vstack([scheduler.result(f) for f in fut])) for stub, fut, _ in items]
        except RECORD_ERRORS as exc:
            fail(label, exc)
            values = None
        else:
            warnings.extend(notes)
            sources.append(source)
        finally:
            for _, _, h in items:
                scheduler.forget(h)
        tick(label)
        return label, values

    for path in files:
        label = path.name
        try:
            record = load_record(path, fs, units, columns)
            units_ = record_units(study, record, directions, highpass_hz, start_s, duration_s,
                                  cases.__getitem__, label)
        except RECORD_ERRORS as exc:
            fail(label, exc)
            tick(label)
            continue
        items = []
        for base, task, stub, _ in units_:
            h = scheduler.share(base)
            items.append((stub, [scheduler.submit(evaluate_block, h, task, X[p]) for p in parts], h))
        in_flight.append((label, items, floor_warnings(units_, label), record_provenance(record)))
        del record, units_
        while len(in_flight) > window:
            label_, values = collect()
            if values is not None:
                yield label_, values
    while in_flight:
        label_, values = collect()
        if values is not None:
            yield label_, values


def evaluate_fleet(source, suspension: str, params: Mapping[str, float], *, study=None,
                   directions: Sequence[str] = ("x",), fs=None, units=None, columns=None, highpass_hz=None,
                   start_s=None, duration_s=None, strict: bool = False, scheduler=None,
                   progress=None) -> FleetEvaluation:
    """Every record of `source` through one design (per record and direction: a_w, travel, floor a_w).

    Parameters
    ----------
    source : str, path or sequence of paths
        A folder of records, a glob pattern, or the files themselves.
    suspension : str
        A suspension of the study (``"passive"``, ``"skyhook"``, ``"mr"``).
    params : mapping
        The design: every design variable of the case, in SI units (k is one of the four springs).
    study : StudyDefinition, optional
        Masses, models and damper sets; default the packaged two-unit study.
    directions : sequence of str, default ("x",)
    fs, units, columns : optional
        Passed to :func:`platform_suspension.excitation.load` for every file.
    highpass_hz : float, optional
        Cut-off of the integration's high-pass [Hz]; default each record's own (1 Hz).
    start_s, duration_s : float, optional
        The window [s]; default per record :func:`~platform_suspension.excitation.default_window`.
    strict : bool, default False
        Stop at the first bad record (an :class:`InputError` naming it) instead of skipping it.
    scheduler : LocalScheduler or DaskScheduler, optional
        Default in process.
    progress : callable, optional
        ``progress(done, total, text)`` after every record.

    Returns
    -------
    FleetEvaluation
    """
    from . import load_study

    study = load_study() if study is None else study
    directions = tuple(directions)
    cases = {d: fleet_case(study, suspension, d, params) for d in directions}
    names = [v.name for v in next(iter(cases.values())).variables]
    files = [Path(p) for p in source] if isinstance(source, (list, tuple)) else record_files(source)
    skipped: list[tuple[str, str]] = []
    warnings: list[str] = []
    sources: list[dict] = []
    rows: list[FleetRow] = []
    X = np.array([[float(params[n]) for n in names]])
    for _, values in stream_fleet(files, study, directions, cases, X, fs=fs, units=units, columns=columns,
                                  highpass_hz=highpass_hz, start_s=start_s, duration_s=duration_s,
                                  strict=strict, scheduler=scheduler, progress=progress, skipped=skipped,
                                  warnings=warnings, sources=sources):
        for stub, F in values:
            rows.append(FleetRow(weighted_rms_acceleration_m_s2=float(F[0, 0]),
                                 rms_relative_displacement_m=float(F[0, 1]),
                                 peak_relative_displacement_m=float(F[0, 2]), **stub))
    order = {p.name: i for i, p in enumerate(files)}
    skipped.sort(key=lambda s: order.get(s[0], 0))
    return FleetEvaluation(suspension, MappingProxyType({k: float(v) for k, v in params.items()}),
                           tuple(rows), tuple(skipped), tuple(warnings), tuple(sources))


@dataclass(frozen=True)
class FleetOptimum:
    """One design for the whole fleet (Eq. 27 on the aggregated metrics).

    Attributes
    ----------
    suspension, direction, aggregate : str
    parameters : Mapping[str, float]
        The optimum design.
    intervals : Mapping[str, list]
        ``{variable: [lower, upper]}``.
    rows : tuple of FleetRow
        Per record: the optimum's metrics.
    skipped : tuple of (str, str)
    optimization : OptimizationResult
        The search (its objectives are the aggregated metrics).
    floor_warnings : tuple of str
        Per record, where the high-pass removed a large share of the floor's weighted vibration.
    sources : tuple of Mapping
        Where each record used came from (:func:`~platform_suspension.excitation.record_provenance`).
    stroke_m : float or None
        The direction's stroke, end stop to end stop [m] (every record's peak travel within
        half of it); None where the study gives none.
    """

    suspension: str
    direction: str
    aggregate: str
    parameters: Mapping[str, float]
    intervals: Mapping[str, list]
    rows: tuple[FleetRow, ...]
    skipped: tuple[tuple[str, str], ...] = ()
    optimization: object = field(default=None, repr=False)
    floor_warnings: tuple[str, ...] = ()
    sources: tuple[Mapping, ...] = field(default=(), repr=False)
    stroke_m: float | None = None

    @property
    def peak_relative_displacement_m(self) -> float:
        """The largest peak travel of the optimum over the records [m]."""
        return max(float(r.peak_relative_displacement_m) for r in self.rows)

    @property
    def at_bound(self) -> tuple[str, ...]:
        """Design variables whose optimum lies on a bound of its search interval (the interval decided it)."""
        return tuple(self.optimization.at_bound)

    @property
    def warnings(self) -> tuple[str, ...]:
        """The records' high-pass warnings, one per variable of the optimum on a bound, with what to
        do, and a stroke no design of the intervals kept on every record."""
        out = self.floor_warnings + tuple(bound_warnings(self, FLEET_WIDEN))
        if self.stroke_m is not None and not self.optimization.feasible:
            out += (f"{self.suspension} {self.direction}: no design of the intervals keeps the peak travel within "
                    f"half the stroke ({0.5 * self.stroke_m:.4g} m of {self.stroke_m:.4g} m) on every record; the "
                    f"least infeasible is reported, peak {self.peak_relative_displacement_m:.4g} m: widen the "
                    f"intervals or give a longer stroke",)
        return out

    def windows(self):
        """``(start, duration)`` if every record shares it, else ``{record: value}`` of each."""
        starts = {r.record: r.window_start_s for r in self.rows}
        durations = {r.record: r.window_duration_s for r in self.rows}
        one = len(set(starts.values())) == 1 and len(set(durations.values())) == 1
        if one:
            return next(iter(starts.values())), next(iter(durations.values()))
        return starts, durations

    def to_dict(self) -> dict:
        start, duration = self.windows()
        res = self.optimization
        return {"suspension": self.suspension, "direction": self.direction, "aggregate": self.aggregate,
                "parameters": dict(self.parameters), "intervals": {k: list(v) for k, v in self.intervals.items()},
                "window_start_s": start, "window_duration_s": duration,
                "aggregated": {"weighted_rms_acceleration_m_s2": float(res.objectives["f_acc"]),
                               "rms_relative_displacement_m": float(res.objectives["f_disp"])},
                "f_op": float(res.fun), "seed": int(res.seed),
                "rows": [r.to_dict() for r in self.rows],
                "skipped": [{"record": n, "error": e} for n, e in self.skipped],
                "at_bound": list(self.at_bound), "warnings": list(self.warnings),
                "peak_relative_displacement_m": self.peak_relative_displacement_m, "stroke_m": self.stroke_m,
                "stroke_constraint": "every record" if self.stroke_m is not None else None}

    def to_pandas(self):
        return rows_frame(self.rows)


class FleetEvaluationFunction:
    """``evaluate(X)`` of a fleet problem: every record's batch, then the aggregate.

    With a stroke, the constraint holds on every record: the largest peak travel over the
    records is at most half the stroke (a fleet design must stay within its end stops on each
    record, whatever the aggregate of the objectives).
    """

    def __init__(self, scheduled: ScheduledEvaluation, how: str, stroke_m: float | None = None) -> None:
        self.scheduled = scheduled
        self.how = how
        self.stroke_m = stroke_m

    def __call__(self, X) -> dict:
        F = self.scheduled.per_base(X)  # (records, n, 3)
        agg = aggregate(F[:, :, :2], self.how, axis=0)
        out = {"f_acc": agg[:, 0], "f_disp": agg[:, 1]}
        if self.stroke_m is not None:
            out[STROKE_CONSTRAINT] = stroke_constraint(np.max(F[:, :, 2], axis=0), self.stroke_m)
        return out


def optimise_fleet(source, suspension: str, direction: str, *, study=None, aggregate_by: str = "mean",
                   intervals=None, fs=None, units=None, columns=None, highpass_hz=None, start_s=None,
                   duration_s=None, strict: bool = False, seed: int = 0, scheduler=None,
                   progress=None) -> FleetOptimum:
    """One design for every record of `source`: Eq. 27 on the fleet's aggregated f_acc and f_disp.

    Parameters
    ----------
    source, suspension, study, fs, units, columns, highpass_hz, start_s, duration_s, strict, scheduler :
        As :func:`evaluate_fleet`.
    direction : str
    aggregate_by : {"mean", "max", "p95"}, default "mean"
        How the records' f_acc and f_disp are combined (each separately) before Eq. 27.
    intervals : mapping, optional
        ``{variable: (lower, upper)}`` replacing the study's.
    seed : int, default 0
    progress : callable, optional
        ``progress(label, total)`` -> context manager yielding ``advance(generation, best)``.

    Returns
    -------
    FleetOptimum
    """
    from ..excitation import record_provenance
    from ..optimization import Problem, WeightedSum, minimize
    from . import load_study
    from .pareto import with_intervals

    if aggregate_by not in AGGREGATES:
        raise InputError(f"unknown aggregate {aggregate_by!r}; choose {', '.join(AGGREGATES)}")
    study = load_study() if study is None else study
    check_two_unit(study)
    study = with_intervals(study, suspension, direction, intervals)
    case = fleet_case(study, suspension, direction)
    # Warned of once here: the scheduler evaluates the candidates without the model's notices.
    warn_command_ranges([case])
    files = [Path(p) for p in source] if isinstance(source, (list, tuple)) else record_files(source)
    bases, tasks, stubs, skipped, notes, sources = [], [], [], [], [], []
    for path in files:
        try:
            record = load_record(path, fs, units, columns)
            units_ = record_units(study, record, (direction,), highpass_hz, start_s, duration_s,
                                  lambda d: case, path.name)
        except RECORD_ERRORS as exc:
            if strict:
                raise InputError(f"{_record_error(path.name, exc)}; fix or remove it, or drop --strict to skip it") from None
            skipped.append((path.name, _without_name(path.name, exc)))
            continue
        (base, task, stub, _), = units_
        bases.append(base)
        tasks.append(task)
        stubs.append(stub)
        notes.extend(floor_warnings(units_, path.name))
        sources.append(record_provenance(record))
    if not bases:
        raise InputError(f"no record of {os.fspath(source)!r} could be used; the first error: {skipped[0][1]}")
    scheduler = LocalScheduler() if scheduler is None else scheduler
    scheduled = ScheduledEvaluation(scheduler, bases, tasks)
    del bases
    try:
        stroke = study.directions[direction].stroke_m
        problem = Problem(case.variables, FleetEvaluationFunction(scheduled, aggregate_by, stroke),
                          objectives=("f_acc", "f_disp"), name=f"fleet {suspension} {direction}",
                          constraints=() if stroke is None else (STROKE_CONSTRAINT,))
        kwargs = dict(scalarization=WeightedSum(study.weight), seed=seed)
        if progress is None:
            res = minimize(problem, study.algorithm, study.termination, **kwargs)
        else:
            with progress(f"fleet {suspension} {direction}", study.termination.max_generations) as advance:
                res = minimize(problem, study.algorithm, study.termination, callback=advance, **kwargs)
        F = scheduled.per_base(res.x[None, :])[:, 0, :]
    finally:
        scheduled.close()
    rows = tuple(FleetRow(weighted_rms_acceleration_m_s2=float(f[0]), rms_relative_displacement_m=float(f[1]),
                          peak_relative_displacement_m=float(f[2]), **s)
                 for s, f in zip(stubs, F))
    return FleetOptimum(suspension, direction, aggregate_by, MappingProxyType(dict(res.parameters)),
                        MappingProxyType({v.name: [v.lower, v.upper] for v in case.variables}), rows,
                        tuple(skipped), res, tuple(notes), tuple(sources), stroke)
