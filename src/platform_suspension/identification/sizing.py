"""Damper sizing: how the MR suspension's benefit depends on the damper's force size.

For one unit of the study's platform (x: the 220 kg lower part with one Bouc-Wen MR damper;
y: the 170 kg upper part with two LuGre dampers), the MR suspension is optimised (k and the
on-off command, the study's search intervals and Eq. 27, seeded differential evolution) for
a sweep of force-size factors of the damper's parent set (every force coefficient
multiplied, the hysteresis shape kept; SPEC 3), and its weighted RMS acceleration a_w is
compared with that of the optimised passive suspension: improvement
``100 (1 - a_w,MR / a_w,passive)`` [%]. Two more sweeps at the calibrated force size:

* *off-state*: only the zero-command coefficients scaled (Bouc-Wen c0a, c1a, alpha_a;
  LuGre sigma0b, sigma1b, sigma2b, F0, F_SB), the command-dependent increments kept, so the
  off-state force changes while the controllable part stays;
* *delay*: a pure delay of the command (0-30 ms), which measured MR dampers show.

The damper model is the reproduction's (Eq. 8-15, Eq. 16-26: no command dynamics) unless a
delay is swept. Everything the optimiser needs comes from the study's public interfaces;
this module is the one place that uses them.

References
----------
.. [1] The study, Eq. 1-30 and Table 1.
.. [2] Spencer B.F., Dyke S.J., Sain M.K., Carlson J.D. (1997). J. Eng. Mech. 123(3),
   230-238.
.. [3] Canudas de Wit C., Olsson H., Astrom K.J., Lischinsky P. (1995). IEEE Trans.
   Autom. Control 40(3), 419-425.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Mapping, Sequence

import numpy as np

from ..errors import InputError

#: Parent and calibrated sets per direction.
SETS = {
    "x": {"parent": "spencer_1997_sd1000", "calibrated": "spencer_1997_sd1000_calibrated"},
    "y": {"parent": "lord_rd1097_lugre_assumed", "calibrated": "lord_rd1097_lugre_calibrated"},
}
#: Zero-command (off-state) coefficients per model.
OFF_STATE_PARAMETERS = {
    "bouc-wen": ("c0a", "c1a", "alpha_a"),
    "lugre": ("sigma0b", "sigma1b", "sigma2b", "F0", "F_SB"),
}
#: Default sweeps.
DEFAULT_OFF_STATE_FACTORS = (0.25, 0.5, 1.0, 2.0, 4.0)
DEFAULT_DELAYS_S = (0.0, 0.005, 0.01, 0.02, 0.03)
#: Default search budget per optimisation (seeded).
DEFAULT_POPULATION = 6
DEFAULT_GENERATIONS = 20
DEFAULT_TOL = 0.002


def default_force_scales(direction: str, calibrated: float) -> tuple[float, ...]:
    """Ten log-spaced force-size factors from 0.02 to 1 (1.7 decades) plus the calibrated one."""
    scales = set(float(f"{s:.4g}") for s in np.geomspace(0.02, 1.0, 10))
    scales.add(float(calibrated))
    return tuple(sorted(scales))


@dataclass(frozen=True)
class SizingPoint:
    """One optimised MR design of the sweep.

    Attributes
    ----------
    force_scale : float
        Force-size factor of the damper relative to its parent set [-].
    improvement_percent : float
        ``100 (1 - a_w,MR / a_w,passive)`` [%].
    command : float
        Optimum command [V or A].
    command_at_bound : bool
        Whether the optimum command lies on a bound of its interval.
    k : float
        Optimum spring stiffness [N/m].
    weighted_rms_acceleration_m_s2 : float
        a_w of the optimised MR suspension [m/s^2].
    rms_relative_displacement_m : float
        Its RMS relative displacement [m].
    off_state_factor : float
        Factor on the zero-command coefficients (1: the set's own).
    delay_s : float
        Command delay [s].
    """

    force_scale: float
    improvement_percent: float
    command: float
    command_at_bound: bool
    k: float
    weighted_rms_acceleration_m_s2: float
    rms_relative_displacement_m: float
    off_state_factor: float = 1.0
    delay_s: float = 0.0

    def to_dict(self) -> dict:
        return {"force_scale": self.force_scale, "improvement_percent": self.improvement_percent,
                "command": self.command, "command_at_bound": self.command_at_bound, "k": self.k,
                "weighted_rms_acceleration_m_s2": self.weighted_rms_acceleration_m_s2,
                "rms_relative_displacement_m": self.rms_relative_displacement_m,
                "off_state_factor": self.off_state_factor, "delay_s": self.delay_s}


@dataclass(frozen=True)
class SizingStudy:
    """Result of :func:`damper_sizing`.

    Attributes
    ----------
    direction : str
    model : str
        ``"mr-bouc-wen"`` or ``"mr-lugre"``.
    parameter_set : str
        Parent set whose force size is swept.
    calibrated_force_scale : float
        Force size of the calibrated set [-].
    passive : Mapping
        The optimised passive suspension (k, c, a_w, RMS displacement).
    points, off_state_points, delay_points : tuple of SizingPoint
    settings : Mapping
        Budget, seed, window, excitation.
    elapsed_s : float
    """

    direction: str
    model: str
    parameter_set: str
    calibrated_force_scale: float
    passive: Mapping
    points: tuple[SizingPoint, ...]
    off_state_points: tuple[SizingPoint, ...]
    delay_points: tuple[SizingPoint, ...]
    settings: Mapping = field(default_factory=dict)
    elapsed_s: float = 0.0

    @property
    def peak(self) -> SizingPoint:
        """The point of largest improvement of the force-size sweep."""
        return max(self.points, key=lambda p: p.improvement_percent)

    def point(self, force_scale: float) -> SizingPoint:
        """The force-size point nearest `force_scale` (log distance)."""
        return min(self.points, key=lambda p: abs(np.log(p.force_scale / force_scale)))

    def to_dict(self) -> dict:
        return {
            "direction": self.direction, "model": self.model, "parameter_set": self.parameter_set,
            "calibrated_force_scale": self.calibrated_force_scale, "passive": dict(self.passive),
            "points": [p.to_dict() for p in self.points],
            "off_state_points": [p.to_dict() for p in self.off_state_points],
            "delay_points": [p.to_dict() for p in self.delay_points],
            "peak": self.peak.to_dict(), "settings": dict(self.settings), "elapsed_s": self.elapsed_s,
            "improvement_definition": "100 (1 - a_w,MR / a_w,passive), both optimised for Eq. 27 on the same window",
        }


def _off_state_set(pset, factor: float):
    """A copy of `pset` with its zero-command coefficients multiplied by `factor`."""
    params = dict(pset.parameters)
    for key in OFF_STATE_PARAMETERS[pset.model]:
        params[key] = params[key] * factor
    return replace(pset, name=f"{pset.name} (off-state x{factor:g})", parameters=MappingProxyType(params))


def damper_sizing(direction: str = "x", *, force_scales: Sequence[float] | None = None,
                  off_state_factors: Sequence[float] | None = DEFAULT_OFF_STATE_FACTORS,
                  delays_s: Sequence[float] | None = DEFAULT_DELAYS_S, seed: int = 0,
                  population_size: int = DEFAULT_POPULATION, max_generations: int = DEFAULT_GENERATIONS,
                  tol: float = DEFAULT_TOL, record=None, progress: bool = False) -> SizingStudy:
    """Improvement of the optimised MR suspension over passive against the damper's force size.

    Parameters
    ----------
    direction : {"x", "y"}
        Unit of the study's platform.
    force_scales : sequence of float, optional
        Force-size factors relative to the parent set; default :func:`default_force_scales`.
    off_state_factors : sequence of float or None
        Factors on the zero-command coefficients at the calibrated size (None: skip).
    delays_s : sequence of float or None
        Command delays at the calibrated size [s] (None: skip).
    seed : int, default 0
        Seed of every optimisation.
    population_size, max_generations, tol : optional
        Search budget of each optimisation (differential evolution, then polish).
    record : Record, optional
        Excitation; default the study's synthetic cabin record.
    progress : bool
        Progress bar on standard error.

    Returns
    -------
    SizingStudy

    Raises
    ------
    InputError
        Unknown direction, non-positive force scale or factor, negative delay.

    References
    ----------
    .. [1] The study, Eq. 8-27 and Table 1.
    """
    from ..excitation import excavator_cabin
    from ..models import SUSPENSION_TYPES, load_parameter_set
    from ..optimization import DifferentialEvolution, Termination, minimize, suspension_problem
    from ..study.definition import load_study
    from ..study.reproduction import optimise_case

    if direction not in SETS:
        raise InputError(f"unknown direction {direction!r}; choose x or y")
    t0 = time.perf_counter()
    study = load_study()
    record = excavator_cabin() if record is None else record
    parent = load_parameter_set(SETS[direction]["parent"])
    calibrated = load_parameter_set(SETS[direction]["calibrated"]).force_scale / parent.force_scale
    scales = default_force_scales(direction, calibrated) if force_scales is None else tuple(force_scales)
    for label, values in (("force scale", scales), ("off-state factor", off_state_factors or ())):
        if not values and label == "force scale":
            raise InputError("give at least one force scale")
        for s in values:
            if not (np.isfinite(s) and s > 0):
                raise InputError(f"{label} must be > 0, got {s!r}; give positive factors")
    for d in delays_s or ():
        if not (np.isfinite(d) and d >= 0):
            raise InputError(f"command delay must be >= 0 s, got {d!r}")
    algorithm = DifferentialEvolution(population_size=population_size, polish=True)
    termination = Termination(max_generations=max_generations, tol=tol)

    case = study.case("mr", direction)
    unit = study.directions[direction]
    cls = SUSPENSION_TYPES[case.model]
    base = record.axis(unit.record_axis)
    jobs = ([("size", s, 1.0, 0.0) for s in scales]
            + [("off", calibrated, f, 0.0) for f in (off_state_factors or ())]
            + [("delay", calibrated, 1.0, d) for d in (delays_s or ())])

    bar = _Bar(progress, len(jobs) + 1)
    with bar:
        bar.describe(f"{direction}: passive")
        passive = optimise_case(study, study.case("passive", direction), record, seed=seed, algorithm=algorithm,
                                termination=termination, progress=False)
        a_pass = passive.weighted_rms_acceleration
        bar.advance()
        out = {"size": [], "off": [], "delay": []}
        for kind, scale, off, delay in jobs:
            bar.describe(f"{direction}: {kind} scale {scale:.3g} off x{off:g} delay {1e3 * delay:g} ms")
            pset = parent if off == 1.0 else _off_state_set(parent, off)
            values = {v.name: v.midpoint for v in case.variables}
            template = cls(**values, parameter_set=pset, force_scale=scale * parent.force_scale, delay=delay)
            variables = tuple(replace(v, unit=template.command_unit) if v.name == "command" else v
                              for v in case.variables)
            problem = suspension_problem(template, variables, unit.mass_kg, base,
                                         integration_time_s=study.integration_time_s, start_s=study.window_start_s,
                                         weight=study.weight, weighting=study.weighting,
                                         name=f"mr {direction} scale {scale:g}")
            res = minimize(problem, algorithm, termination, seed=seed, progress=False)
            p = res.parameters
            out[kind].append(SizingPoint(
                force_scale=float(scale), improvement_percent=float(100.0 * (1.0 - res.weighted_rms_acceleration / a_pass)),
                command=float(p["command"]), command_at_bound="command" in res.at_bound, k=float(p["k"]),
                weighted_rms_acceleration_m_s2=float(res.weighted_rms_acceleration),
                rms_relative_displacement_m=float(res.rms_relative_displacement), off_state_factor=float(off),
                delay_s=float(delay)))
            bar.advance()

    settings = {
        "seed": int(seed), "population_size": int(population_size), "max_generations": int(max_generations),
        "tol": float(tol), "polish": True, "excitation": str(record.name),
        "integration_time_s": float(study.integration_time_s), "window_start_s": float(study.window_start_s),
        "weight": float(study.weight), "mass_kg": float(unit.mass_kg),
        "intervals": {v.name: [v.lower, v.upper] for v in case.variables},
        "off_state_parameters": list(OFF_STATE_PARAMETERS[parent.model]),
        "damper_model": "the reproduction's (no command dynamics); delay only in delay_points",
    }
    passive_summary = {"k": float(passive.parameters["k"]), "c": float(passive.parameters["c"]),
                       "weighted_rms_acceleration_m_s2": float(a_pass),
                       "rms_relative_displacement_m": float(passive.rms_relative_displacement)}
    return SizingStudy(direction=direction, model=case.model, parameter_set=parent.name,
                       calibrated_force_scale=float(calibrated), passive=MappingProxyType(passive_summary),
                       points=tuple(out["size"]), off_state_points=tuple(out["off"]),
                       delay_points=tuple(out["delay"]), settings=MappingProxyType(settings),
                       elapsed_s=time.perf_counter() - t0)


class _Bar:
    def __init__(self, enabled: bool, total: int):
        self.enabled, self.total = enabled, total
        self._p = self._task = None

    def __enter__(self):
        if self.enabled:
            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

            self._p = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                               TimeElapsedColumn(), console=Console(stderr=True))
            self._p.__enter__()
            self._task = self._p.add_task("sizing", total=self.total)
        return self

    def __exit__(self, *exc):
        if self._p is not None:
            self._p.__exit__(*exc)
        return False

    def describe(self, text: str) -> None:
        if self._p is not None:
            self._p.update(self._task, description=text)

    def advance(self) -> None:
        if self._p is not None:
            self._p.advance(self._task)


def plot_sizing(study: SizingStudy):
    """Improvement over passive against the damper's force size (log x), with the other sweeps.

    Left: the force-size sweep, calibrated and full-size dampers marked, zero line (below
    it the MR suspension is worse than passive), optimum command on its bound shown hollow.
    Right: the off-state and delay sweeps at the calibrated size.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=(12.0, 4.8), layout="constrained")
    ax, ax_off, ax_del = fig.subplots(1, 3, gridspec_kw={"width_ratios": [2.2, 1, 1]})
    s = np.array([p.force_scale for p in study.points])
    imp = np.array([p.improvement_percent for p in study.points])
    bound = np.array([p.command_at_bound for p in study.points])
    floor = -100.0  # below this the MR suspension is far worse than passive: drawn on the floor
    shown = np.maximum(imp, floor)
    clipped = imp < floor
    ax.plot(s, shown, "-", color="tab:red", lw=1.5)
    inside = ~bound & ~clipped
    ax.plot(s[inside], shown[inside], "o", color="tab:red", label="optimum command inside its interval")
    ax.plot(s[bound & ~clipped], shown[bound & ~clipped], "o", mfc="white", color="tab:red",
            label="optimum command on its bound")
    if np.any(clipped):
        ax.plot(s[clipped], shown[clipped], "v", color="tab:red", label=f"below {floor:g} % (off scale)")
    ax.set_ylim(min(float(shown.min()), 0.0) - 8.0, max(float(shown.max()), 0.0) + 8.0)
    ax.axhline(0.0, color="0.3", lw=1.0)
    ax.text(s.min(), 0.0, " passive", va="bottom", ha="left", fontsize=8, color="0.3")
    cal = study.calibrated_force_scale
    top, bottom = ax.get_ylim()[1], ax.get_ylim()[0]
    ax.axvline(cal, color="tab:blue", ls="--", lw=1.0)
    ax.text(cal, top, f"calibrated {cal:.3g} ", va="top", ha="right", rotation=90, fontsize=8, color="tab:blue")
    ax.axvline(1.0, color="0.4", ls=":", lw=1.0)
    ax.text(1.0, bottom, " full size", va="bottom", ha="right", rotation=90, fontsize=8, color="0.4")
    peak = study.peak
    ax.annotate(f"peak {peak.improvement_percent:.1f} % at {peak.force_scale:.3g}",
                (peak.force_scale, peak.improvement_percent), textcoords="offset points", xytext=(0, -16),
                ha="center", fontsize=8)
    ax.set_xscale("log")
    ax.set_xlabel(f"force-size factor of {study.parameter_set} [-]")
    ax.set_ylabel("improvement of a_w over optimised passive [%]")
    ax.set_title(f"MR damper size, direction {study.direction} ({study.model})")
    ax.grid(alpha=0.3, which="both")
    ax.legend(loc="lower center", fontsize=8)
    for axis, pts, key, label, xfac in ((ax_off, study.off_state_points, "off_state_factor",
                                        "factor on the zero-command coefficients [-]", 1.0),
                                       (ax_del, study.delay_points, "delay_s", "command delay [ms]", 1e3)):
        if pts:
            x = np.array([getattr(p, key) for p in pts]) * xfac
            axis.plot(x, [p.improvement_percent for p in pts], "o-", color="tab:purple")
        axis.axhline(0.0, color="0.3", lw=1.0)
        axis.set_xlabel(label)
        axis.set_title(f"at the calibrated size {cal:.3g}")
        axis.grid(alpha=0.3)
    if study.off_state_points:
        factors = sorted({p.off_state_factor for p in study.off_state_points})
        ax_off.set_xscale("log")
        ax_off.set_xticks(factors, [f"{f:g}" for f in factors])
        ax_off.minorticks_off()
    return fig
