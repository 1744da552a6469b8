"""Identification of MR damper parameter sets from measured force (Bouc-Wen or LuGre).

Every parameter of the model, its command dependence, the command filter rate eta, the
accumulator force k1 x0 (Bouc-Wen) and optionally a pure command delay are fitted to the
measured force of one or more damper tests (:class:`~platform_suspension.identification.
test_data.DamperTest`) with the damper on the element scheme
(:func:`~platform_suspension.simulation.stroke.damper_force_response`):

1. *Start*: a parameter set (default: Spencer et al. 1997 for Bouc-Wen, the assumed RD-1097
   set for LuGre) whose force coefficients are first scaled by the least-squares factor
   between its predicted and the measured force (the force of both models is proportional
   to that factor, SPEC 3), so that a set of another size starts at the right size.
2. *Global search*: :func:`scipy.optimize.differential_evolution` with a fixed seed over
   bounds a factor `span` either side of the start (log-scaled for coefficients, linear
   for n, beta / gamma, the preload and the delay), the start itself in the first
   population. A start set without a command filter searches the filter's time constant
   ``tau = 1 / eta`` from 0 (no filter, the start) to 0.1 s, so that the start is a
   candidate and no filter is a possible answer.
3. *Polish*: :func:`scipy.optimize.least_squares` (trust-region reflective, inside the
   same bounds) on the force residual.

The misfit is the sum over training tests of the squared normalised RMS error
``(RMS(F_model - F_measured) / std(F_measured))^2``, evaluated at every `stride`-th sample
of a simulation at every sample with `substeps` sub-steps (the reported errors use the full
records at the default 20 kHz integration; on the SD-1000 record, one Runge-Kutta step per
sample is within 0.12 % of the force's spread of it). Deterministic for a seed.

The held-out part of a training record (``train_fraction < 1``) is validated as the
continuation of its record: the model runs over the whole record, driven by its measured
motion and command only, and its force is compared with the measured one after the split.
Its internal states and filtered command at the split are then the model's own, as they
would be in service; a run started from rest there would add a start-up transient that no
set avoids (for a LuGre damper, a tenth of a second that can triple the error). Validation
records given on their own start from rest, as every record does.

References
----------
.. [1] Spencer B.F., Dyke S.J., Sain M.K., Carlson J.D. (1997). Phenomenological model for
   magnetorheological dampers. J. Eng. Mech. 123(3), 230-238.
.. [2] Canudas de Wit C., Olsson H., Astrom K.J., Lischinsky P. (1995). A new model for
   control of systems with friction. IEEE Trans. Autom. Control 40(3), 419-425.
.. [3] Storn R., Price K. (1997). Differential evolution - a simple and efficient heuristic
   for global optimization over continuous spaces. J. Global Optim. 11, 341-359.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Mapping, Sequence

import numpy as np

from ..errors import InputError, SimulationError
from ..models.parameter_sets import MODEL_PARAMETERS, SCALED_PARAMETERS, DamperParameterSet, load_parameter_set
from ..simulation.stroke import DamperTestRun, damper_force_response, damper_vector, normalised_rms_error, rms_error
from .bounds import BoundHit, bound_hits, parameter_unit

#: Default start set per model.
DEFAULT_START = {"bouc-wen": "spencer_1997_sd1000", "lugre": "lord_rd1097_lugre_assumed"}
#: Models that can be identified.
MODELS = tuple(MODEL_PARAMETERS)
#: Command filter rate bounds when the start set has none [1/s] (1/eta from 1 ms to 0.1 s).
ETA_BOUNDS = (10.0, 1000.0)
#: Bounds of the command filter's time constant 1 / eta, searched when the start set has no
#: filter [s]: 0 is no filter (the start), the upper bound that of ETA_BOUNDS.
TAU_BOUNDS = (0.0, 1.0 / ETA_BOUNDS[0])
#: Delay bounds [s] (measured MR response times are 5-25 ms).
DELAY_BOUNDS = (0.0, 0.03)
#: Exponent bounds of the Bouc-Wen model.
N_BOUNDS = (1.0, 3.0)
#: Bounds of beta / gamma (gamma >= |beta| keeps the loop dissipative; > -1 keeps z bounded).
BETA_RATIO_BOUNDS = (-0.9, 1.0)


@dataclass(frozen=True)
class FitVariable:
    """One searched quantity.

    Attributes
    ----------
    name : str
        Parameter name, or ``"beta_ratio"`` (beta / gamma), ``"preload"`` (k1 x0 [N]) or
        ``"tau"`` (the command filter's time constant 1 / eta [s], 0 for no filter).
    lower, upper : float
        Bounds in the parameter's unit.
    log : bool
        Searched on log10 of the value.
    start : float
        Start value.
    """

    name: str
    lower: float
    upper: float
    log: bool
    start: float

    def to_search(self, value: float) -> float:
        return math.log10(value) if self.log else float(value)

    def from_search(self, q: float) -> float:
        return 10.0 ** q if self.log else float(q)

    @property
    def search_bounds(self) -> tuple[float, float]:
        return (self.to_search(self.lower), self.to_search(self.upper))


@dataclass(frozen=True)
class RecordError:
    """Fit quality on one record.

    Attributes
    ----------
    record : str
        Record (or segment) name.
    role : str
        ``"training"`` or ``"validation"``.
    normalised_rms_error : float
        RMS force error / std of the measured force [-].
    rms_force_error_N : float
        RMS force error [N].
    samples : int
        Number of samples.
    duration_s : float
        Its duration [s].
    """

    record: str
    role: str
    normalised_rms_error: float
    rms_force_error_N: float
    samples: int
    duration_s: float

    def to_dict(self) -> dict:
        return {"record": self.record, "role": self.role, "normalised_rms_error": self.normalised_rms_error,
                "rms_force_error_N": self.rms_force_error_N, "samples": self.samples, "duration_s": self.duration_s}


@dataclass(frozen=True)
class IdentificationResult:
    """An identified damper parameter set and how it was obtained.

    Attributes
    ----------
    model : str
        ``"bouc-wen"`` or ``"lugre"``.
    parameters : Mapping[str, float]
        Identified parameters, SI (with ``eta`` and, when fitted, ``delay``).
    parameter_set : DamperParameterSet
        The identified set (status ``"identified"``), usable wherever a set is.
    start_set : str
        Name of the start set.
    start_force_scale : float
        Least-squares force factor applied to the start set [-].
    start_errors, errors : tuple of RecordError
        Quality of the (scaled) start set and of the identified set on every training and
        validation record.
    variables : tuple of FitVariable
        What was searched, within which bounds.
    settings : Mapping
        Seed, search budget, stride, sub-steps, training fraction, and ``at_bound``: the
        names of `bound_hits`.
    evaluations : int
        Number of simulations of the search and the polish.
    elapsed_s : float
        Wall time [s].
    command_range : tuple of float
        Range of the command the training records span [command unit].
    command_unit : str
        Unit of the command.
    tests, forces : tuple
        The training and validation records (or parts) the errors are on, and the identified
        set's force on each [N] (a held-out part as the continuation of its record).
    bound_hits : tuple of BoundHit
        The searched quantities that ended on a bound of their interval (the bounds, not the
        data, set them; :func:`~platform_suspension.identification.bounds.bound_hits`).
    """

    model: str
    parameters: Mapping[str, float]
    parameter_set: DamperParameterSet
    start_set: str
    start_force_scale: float
    start_errors: tuple[RecordError, ...]
    errors: tuple[RecordError, ...]
    variables: tuple[FitVariable, ...]
    settings: Mapping
    evaluations: int
    elapsed_s: float
    command_range: tuple[float, float]
    command_unit: str
    tests: tuple = field(default=(), repr=False, compare=False)
    forces: tuple = field(default=(), repr=False, compare=False)
    bound_hits: tuple[BoundHit, ...] = ()

    def error(self, role: str) -> tuple[RecordError, ...]:
        """The errors of one role (``"training"`` or ``"validation"``)."""
        return tuple(e for e in self.errors if e.role == role)


def _variables(model: str, start: Mapping[str, float], span: float, fit_delay: bool) -> list[FitVariable]:
    out: list[FitVariable] = []

    def log_var(name, value, lo=None, hi=None):
        if value > 0:
            lower = value / span if lo is None else lo
            upper = value * span if hi is None else hi
            out.append(FitVariable(name, lower, upper, True, float(value)))
        else:
            out.append(FitVariable(name, 0.0, 1.0, False, 0.0))

    if model == "bouc-wen":
        for name in ("c0a", "c0b", "c1a", "c1b", "k0", "k1", "alpha_a", "alpha_b", "gamma", "A"):
            log_var(name, start[name])
        ratio = start["beta"] / start["gamma"]
        out.append(FitVariable("beta_ratio", *BETA_RATIO_BOUNDS, False, min(max(ratio, BETA_RATIO_BOUNDS[0]),
                                                                           BETA_RATIO_BOUNDS[1])))
        out.append(FitVariable("n", *N_BOUNDS, False, min(max(start["n"], N_BOUNDS[0]), N_BOUNDS[1])))
        preload = start["k1"] * start["x0"]
        out.append(FitVariable("preload", 0.0, max(3.0 * preload, 1.0), False, preload))
    else:
        for name in MODEL_PARAMETERS["lugre"]:
            log_var(name, start[name])
    eta = start.get("eta")
    if eta:
        log_var("eta", eta, max(eta / span, ETA_BOUNDS[0] / 10), eta * span)
    else:
        # No filter in the start: search the time constant from 0 (no filter, the start itself).
        out.append(FitVariable("tau", *TAU_BOUNDS, False, 0.0))
    if fit_delay:
        d0 = min(max(float(start.get("delay", 0.0)), DELAY_BOUNDS[0]), DELAY_BOUNDS[1])
        out.append(FitVariable("delay", *DELAY_BOUNDS, False, d0))
    return out


def _parameters(model: str, variables: Sequence[FitVariable], q: np.ndarray, fixed: Mapping[str, float]) -> dict:
    values = {v.name: v.from_search(float(x)) for v, x in zip(variables, q)}
    p = dict(fixed)
    for name, value in values.items():
        if name == "tau":  # the filter's time constant: eta = 1 / tau, 0 for no filter
            if value > 0.0:
                p["eta"] = 1.0 / value
            else:
                p.pop("eta", None)
        elif name not in ("beta_ratio", "preload"):
            p[name] = value
    if model == "bouc-wen":
        p["beta"] = values["beta_ratio"] * p["gamma"]
        p["x0"] = values["preload"] / p["k1"] if p["k1"] > 0 else 0.0
    return p


class _Misfit:
    """Force residual of a parameter vector on the training tests (the damper on the element scheme)."""

    def __init__(self, model, variables, fixed, tests, stride, substeps, parameter_set):
        self.model = model
        self.variables = variables
        self.fixed = fixed
        self.tests = tests
        self.stride = stride
        self.runs = [DamperTestRun(parameter_set, t.displacement, t.velocity, t.command, t.fs, substeps)
                     for t in tests]
        self.weights = [1.0 / (np.std(t.force) * math.sqrt(t.force[::stride].size)) for t in tests]
        self.evaluations = 0

    def residual(self, q) -> np.ndarray:
        self.evaluations += 1
        p = _parameters(self.model, self.variables, np.asarray(q), self.fixed)
        vec = _vector(self.model, p)
        eta = p.get("eta", 0.0)
        delay = p.get("delay", 0.0)
        parts = []
        for t, run, w in zip(self.tests, self.runs, self.weights):
            try:
                force, _, _ = run.run(vec, eta, delay)
            except SimulationError:  # a diverged candidate
                force = np.full(t.force.size, np.nan)
            r = (force[::self.stride] - t.force[::self.stride]) * w
            if not np.all(np.isfinite(r)):
                r = np.full(r.size, 10.0 * w * np.std(t.force))
            parts.append(r)
        return np.concatenate(parts)

    def __call__(self, q) -> float:
        r = self.residual(q)
        return float(r @ r)


def _vector(model: str, p: Mapping[str, float]) -> tuple:
    from ..models.bouc_wen import bouc_wen_vector
    from ..models.lugre import lugre_vector

    return bouc_wen_vector(p) if model == "bouc-wen" else lugre_vector(p)


def _start_scale(pset: DamperParameterSet, tests, substeps: int) -> float:
    """Least-squares factor between the start set's force and the measured force (through 0)."""
    num = den = 0.0
    for t in tests:
        f = damper_force_response(pset, t.displacement, t.velocity, t.command, t.fs, substeps=substeps,
                                  force_scale=1.0 / pset.force_scale).force
        num += float(f @ t.force)
        den += float(f @ f)
    if not den > 0 or not num > 0:
        return 1.0
    return num / den


def _predicted_forces(pset, tests, training, held_out, validation) -> list[np.ndarray]:
    """The model force on each of ``training + held_out + validation`` (module docstring).

    `training` and `held_out` are the two parts of `tests` (none held out: `training` is
    `tests`); each record runs once, over its whole length, and its parts are cut from that
    run, so a training part is exactly its run from rest and a held-out part continues it.
    """
    whole = [damper_force_response(pset, t.displacement, t.velocity, t.command, t.fs).force for t in tests]
    forces = [f[:part.n_samples] for f, part in zip(whole, training)]
    forces += [f[f.size - part.n_samples:] for f, part in zip(whole, held_out)]
    forces += [damper_force_response(pset, v.displacement, v.velocity, v.command, v.fs).force for v in validation]
    return forces


def _errors(forces, tests, roles) -> list[RecordError]:
    return [RecordError(t.name, role, normalised_rms_error(f, t.force), rms_error(f, t.force), t.n_samples,
                        t.duration_s) for f, t, role in zip(forces, tests, roles)]


def identify_damper(tests, *, model: str = "bouc-wen", start_from=None, validation=(), train_fraction: float = 0.6,
                    seed: int = 0, fit_delay: bool = True, span: float = 10.0, popsize: int = 6,
                    maxiter: int = 40, polish_evaluations: int = 600, stride: int = 3, substeps: int = 1,
                    name: str = "identified_damper", progress: bool = False) -> IdentificationResult:
    """Identify a Bouc-Wen or LuGre parameter set from measured damper tests.

    Parameters
    ----------
    tests : DamperTest or sequence of DamperTest
        Training records (imposed motion, command, measured force).
    model : {"bouc-wen", "lugre"}
        Model to identify.
    start_from : str, path or DamperParameterSet, optional
        Start set of the model; default :data:`DEFAULT_START`.
    validation : sequence of DamperTest
        Records only evaluated, not fitted.
    train_fraction : float, default 0.6
        Share of each training record (its beginning) that is fitted; the rest is held out
        and reported as validation, as the continuation of the record (module docstring).
        1 fits the whole records.
    seed : int, default 0
        Seed of the differential evolution.
    fit_delay : bool, default True
        Also fit a pure command delay (0-30 ms).
    span : float, default 10
        Bounds of a coefficient: its start value divided and multiplied by `span`.
    popsize, maxiter : int
        Differential evolution population (per variable) and generations.
    polish_evaluations : int
        Largest number of simulations of the least-squares polish.
    stride : int, default 3
        Residual at every `stride`-th sample (the simulation runs at every sample).
    substeps : int, default 1
        Sub-steps per sample of the simulation inside the fit.
    name : str
        Name of the identified set.
    progress : bool
        Show a progress bar on standard error.

    Returns
    -------
    IdentificationResult

    Raises
    ------
    InputError
        Unknown model, a start set of another model, bad settings, no training record.

    References
    ----------
    .. [1] Spencer et al. (1997), Eq. 1-7 (model and command filter).
    .. [2] Canudas de Wit et al. (1995) (LuGre).
    .. [3] Storn and Price (1997) (differential evolution).
    """
    from scipy.optimize import differential_evolution, least_squares

    from .test_data import DamperTest

    t_start = time.perf_counter()
    if model not in MODELS:
        raise InputError(f"unknown damper model {model!r}; choose one of {', '.join(MODELS)}")
    if isinstance(tests, DamperTest):
        tests = [tests]
    tests = list(tests)
    if not tests:
        raise InputError("identification needs at least one training record; give a damper test file")
    validation = list(validation)
    if not (0.0 < train_fraction <= 1.0):
        raise InputError(f"train fraction must be in (0, 1], got {train_fraction:g}; give e.g. 0.6")
    for label, value, least in (("popsize", popsize, 2), ("maxiter", maxiter, 1), ("stride", stride, 1),
                                ("substeps", substeps, 1), ("polish evaluations", polish_evaluations, 0)):
        if isinstance(value, bool) or int(value) != value or value < least:
            raise InputError(f"{label} must be a whole number >= {least}, got {value!r}")
    if not (span > 1.0):
        raise InputError(f"span must be > 1, got {span:g}; give e.g. 10")
    units = {t.command_unit for t in tests + validation}
    if len(units) > 1:
        raise InputError(f"the records' commands are in different units ({', '.join(sorted(units))}); "
                         "identify from records of one command unit")
    start = load_parameter_set(start_from or DEFAULT_START[model])
    if start.model != model:
        raise InputError(f"start set {start.name!r} is a {start.model} set; give a {model} set for --model {model}")

    if train_fraction < 1.0:
        training = [t.segment(0.0, train_fraction, name=f"{t.name} [first {100 * train_fraction:g} %]") for t in tests]
        held_out = [t.segment(train_fraction, 1.0, name=f"{t.name} [last {100 * (1 - train_fraction):g} %]")
                    for t in tests]
    else:
        training, held_out = list(tests), []
    validating = held_out + validation

    base = start.scaled_parameters(1.0)
    factor = _start_scale(start, training, substeps)
    start_params = {k: (v * factor if k in SCALED_PARAMETERS[model] else v) for k, v in base.items()}
    start_set = _make_set(start_params, model, start.name + " (force-scaled start)", "assumed", start.command_unit,
                          start.command_range, "")
    variables = _variables(model, start_params, float(span), fit_delay)
    fixed = dict(start_params)
    misfit = _Misfit(model, variables, fixed, training, int(stride), int(substeps), start)
    bounds = [v.search_bounds for v in variables]
    q0 = np.array([v.to_search(min(max(v.start, v.lower), v.upper)) for v in variables])

    bar = _Bar(progress, int(maxiter))
    with bar:
        bar.phase("global search (differential evolution)", int(maxiter))

        def callback(*_args, **_kw):
            bar.advance()

        de = differential_evolution(misfit, bounds, seed=int(seed), popsize=int(popsize), maxiter=int(maxiter),
                                    tol=1e-6, mutation=(0.5, 1.0), recombination=0.7, polish=False, x0=q0,
                                    init="latinhypercube", callback=callback, updating="immediate")
        q = de.x
        if polish_evaluations > 0:
            bar.phase("local polish (least squares)", int(polish_evaluations))
            before = misfit.evaluations

            def residual(qq):
                bar.set(misfit.evaluations - before)
                return misfit.residual(qq)

            lo = np.array([b[0] for b in bounds])
            hi = np.array([b[1] for b in bounds])
            ls = least_squares(residual, np.clip(q, lo, hi), bounds=(lo, hi), method="trf", x_scale="jac",
                               diff_step=1e-4, max_nfev=max(1, int(polish_evaluations) // (len(q) + 1)))
            if float(ls.fun @ ls.fun) <= misfit(q):
                q = ls.x
        bar.phase("errors on every record", 1)
        params = _parameters(model, variables, q, fixed)
        if not fit_delay:
            params.pop("delay", None)
        lo_c, hi_c = _command_range(training)
        pset = _make_set(params, model, name, "identified", tests[0].command_unit, (lo_c, hi_c), "")
        parts = training + validating
        roles = ["training"] * len(training) + ["validation"] * len(validating)
        start_errors = _errors(_predicted_forces(start_set, tests, training, held_out, validation), parts, roles)
        forces = _predicted_forces(pset, tests, training, held_out, validation)
        errors = _errors(forces, parts, roles)
        bar.set(1)

    settings = {
        "seed": int(seed), "model": model, "start_from": start.name, "train_fraction": float(train_fraction),
        "fit_delay": bool(fit_delay), "span": float(span), "popsize": int(popsize), "maxiter": int(maxiter),
        "polish_evaluations": int(polish_evaluations), "stride": int(stride), "substeps": int(substeps),
        "search": (f"scipy.optimize.differential_evolution (seed {int(seed)}, popsize {int(popsize)} per variable, "
                   f"maxiter {int(maxiter)}, start set in the first population), then scipy.optimize.least_squares "
                   f"(trf, at most {int(polish_evaluations)} simulations)"),
        "misfit": (f"sum over training records of (RMS force error / std of measured force)^2, residual at one "
                   f"sample in {int(stride)}, simulation at every sample with {int(substeps)} sub-steps"),
        "generations": int(de.nit),
    }
    hits = bound_hits(variables, q, tests[0].command_unit)
    settings["at_bound"] = [h.name for h in hits]
    return IdentificationResult(
        model=model, parameters=MappingProxyType(dict(params)), parameter_set=pset, start_set=start.name,
        start_force_scale=float(factor), start_errors=tuple(start_errors), errors=tuple(errors),
        variables=tuple(variables), settings=MappingProxyType(settings), evaluations=int(misfit.evaluations),
        elapsed_s=time.perf_counter() - t_start, command_range=(lo_c, hi_c), command_unit=tests[0].command_unit,
        tests=tuple(parts), forces=tuple(forces), bound_hits=hits,
    )


def _command_range(tests) -> tuple[float, float]:
    """Command range the records span: 0.5th to 99.5th percentile (clipped at 0), 3 decimals."""
    c = np.concatenate([t.command for t in tests])
    lo = max(0.0, round(float(np.percentile(c, 0.5)), 3))
    hi = round(float(np.percentile(c, 99.5)), 3)
    if not hi > lo:
        raise InputError("the training records' command does not vary; identify from tests at several command levels")
    return lo, hi


def _make_set(params, model, name, status, unit, command_range, notes) -> DamperParameterSet:
    return DamperParameterSet(name=name, model=model, status=status, citation="", command_unit=unit,
                              command_range=tuple(float(c) for c in command_range),
                              parameters=MappingProxyType(dict(params)), notes=notes)


class _Bar:
    """A rich progress bar on standard error (or nothing)."""

    def __init__(self, enabled: bool, total: int):
        self.enabled = enabled
        self._progress = None
        self._task = None

    def __enter__(self):
        if self.enabled:
            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

            self._progress = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                                      TimeElapsedColumn(), console=Console(stderr=True))
            self._progress.__enter__()
        return self

    def __exit__(self, *exc):
        if self._progress is not None:
            self._progress.__exit__(*exc)
        return False

    def phase(self, description: str, total: int) -> None:
        if self._progress is not None:
            if self._task is not None:
                self._progress.update(self._task, completed=self._progress.tasks[-1].total)
            self._task = self._progress.add_task(description, total=total)

    def advance(self) -> None:
        if self._progress is not None:
            self._progress.advance(self._task)

    def set(self, completed: int) -> None:
        if self._progress is not None:
            self._progress.update(self._task, completed=completed)


# ------------------------------------------------------------------------------ set file

def _toml(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise InputError(f"cannot store the non-finite value {value!r} in a parameter file")
        return repr(value)
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"').replace("\n", " ") + '"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    raise InputError(f"cannot store a {type(value).__name__} in a parameter file")


def identified_set_text(result: IdentificationResult, *, name: str, command_line: str,
                        records: Sequence[str], validation_records: Sequence[str] = ()) -> str:
    """The TOML text of an identified parameter set (readable by ``load_parameter_set``).

    Parameters
    ----------
    result : IdentificationResult
    name : str
        Set name.
    command_line : str
        The command that produced it.
    records, validation_records : sequence of str
        Paths of the training and validation records as given.
    """
    s = result.settings
    unit = result.command_unit
    lines = [
        f"# MR damper parameter set identified from measured force ({result.model} model).",
        f"# Written by: {command_line}",
        "# Rerun that command to reproduce it (deterministic for the seed).",
        f"# Fitted on the first {100 * s['train_fraction']:g} % of each training record"
        + (f"; the last {100 * (1 - s['train_fraction']):g} % is held out for validation (as the record's "
           "continuation)." if s["train_fraction"] < 1 else "."),
        "# Errors: RMS of the force error / standard deviation of the measured force, at 20 kHz integration.",
    ]
    for e in result.errors:
        lines.append(f"#   {e.role:10s} {e.record}: {e.normalised_rms_error:.4f} ({e.rms_force_error_N:.1f} N)")
    lines += [
        "",
        f"name = {_toml(name)}",
        f"model = {_toml(result.model)}",
        'status = "identified"',
        f"citation = {_toml('Identified with platform-suspension from the records ' + ', '.join(records) + '; model of ' + ('Spencer, Dyke, Sain, Carlson (1997), J. Eng. Mech. 123(3), 230-238' if result.model == 'bouc-wen' else 'Canudas de Wit, Olsson, Astrom, Lischinsky (1995), IEEE Trans. Autom. Control 40(3), 419-425'))}",
        f"command_unit = {_toml(unit)}",
        f"command_range = {_toml(list(result.command_range))}  # {unit}, 0.5-99.5 percentile of the training command",
        f"notes = {_toml('Identified, not published: valid for motions and commands like those of its records (see [identification]).')}",
        "",
        "[parameters]",
    ]
    for key, value in result.parameters.items():
        lines.append(f"{key} = {_toml(float(value))}  # {parameter_unit(key, unit, with_note=True)}")
    lines += [
        "",
        "[identification]",
        f"command = {_toml(command_line)}",
        f"records = {_toml(list(records))}",
        f"validation_records = {_toml(list(validation_records))}",
        f"start_from = {_toml(result.start_set)}",
        f"start_force_scale = {_toml(float(result.start_force_scale))}",
        f"seed = {s['seed']}",
        f"train_fraction = {_toml(s['train_fraction'])}",
        f"fit_delay = {_toml(s['fit_delay'])}",
        f"search = {_toml(s['search'])}",
        f"misfit = {_toml(s['misfit'])}",
        f"span = {_toml(s['span'])}",
        f"generations = {s['generations']}",
        f"at_bound = {_toml(list(s['at_bound']))}  # searched quantities that ended on a bound of their interval",
        f"evaluations = {result.evaluations}",
        f"elapsed_s = {_toml(round(result.elapsed_s, 1))}",
        "",
        "[identification.bounds]",
        "# Searched quantity = [lower, upper]; beta_ratio = beta / gamma, preload = k1 x0 [N].",
        "# tau = 1 / eta [s], the command filter's time constant (0: no filter).",
    ]
    for v in result.variables:
        lines.append(f"{v.name} = {_toml([float(v.lower), float(v.upper)])}  # {'log' if v.log else 'linear'}, start {v.start:.6g}")
    for title, errs in (("errors", result.errors), ("start_errors", result.start_errors)):
        for e in errs:
            lines += ["", f"[[identification.{title}]]"]
            lines += [f"{k} = {_toml(v)}" for k, v in e.to_dict().items()]
    return "\n".join(lines) + "\n"
