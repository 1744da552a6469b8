"""Calibrations of the reproduction: the synthetic cabin record and the MR dampers' force size.

Both are commands anyone can rerun (``platform-suspension calibrate excitation | dampers |
all``); each stores its result as data together with its inputs (targets, seeds, intervals,
tolerances, number of evaluations, the command that made it).

Excitation (SPEC 4)
-------------------
The embedded record (:func:`platform_suspension.excitation.excavator_cabin`) is fitted per
axis in two steps, on the realised record (its seed and its T-second window):

1. *Shape* - three factors: the broadband level below 1.9 Hz (the content just above the
   1 Hz high-pass, which makes a soft spring cost travel), the broadband level above 3.5 Hz,
   and the digging-line RMS. They are chosen (Nelder-Mead on log-factors) so that the
   Eq. 27 optimum of the passive unit lands as near as possible to the paper's passive
   optimum and the ratio f_disp / f_acc at the paper's optimum is as near as possible to
   the paper's. The optimum location does not depend on the amplitude (Eq. 27 is
   normalised), so this step runs in the frequency domain
   (:mod:`platform_suspension.optimization.spectral`) on the window's spectrum, in
   milliseconds per design. The digging component must keep at least half of the
   Wd-weighted mean square (the digging frequency dominates the study's record).
2. *Amplitude* - one factor per axis (digging RMS x g, broadband PSD x g^2) so that the
   time-domain simulation of the paper's passive optimum gives the paper's weighted RMS
   acceleration. The passive unit is linear, so one step is exact.

What cannot be matched is stated with its evidence (:func:`displacement_ratio_bound`): for
the passive unit f_disp / f_acc >= min_f m / (|W_d(f)| |4k + j 2 pi f c|) whatever the
spectrum, and at the paper's passive optimum that bound exceeds the paper's ratio.

Dampers (SPEC 3)
----------------
Each MR damper set gets one force-size factor, found by a root search on the improvement
of the optimised MR suspension over the optimised passive one (each step a full seeded
optimisation of the MR case), and is stored as a calibrated set file in
``suspensions/data`` that derives from the published (Bouc-Wen) or assumed (LuGre) set.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from ..errors import InputError
from ..iso2631.weightings import weighting_response
from ..optimization import Problem, Termination, minimize
from ..optimization.spectral import SpectralPassiveMetrics, passive_unit_response
from .definition import StudyDefinition, load_study

#: Command lines that produce the calibrations (recorded with them).
EXCITATION_COMMAND = "platform-suspension calibrate excitation"
DAMPERS_COMMAND = "platform-suspension calibrate dampers"

#: Targets and tolerances of SPEC 3-4.
ROW_TOLERANCE_PERCENT = 5.0
OPTIMUM_TOLERANCE_PERCENT = 10.0
IMPROVEMENT_TOLERANCE_POINTS = 2.0

#: Knot groups of the shape factors [Hz]: broadband knots below / above these frequencies.
LOW_BAND_BELOW_HZ = 1.9
HIGH_BAND_ABOVE_HZ = 3.5
#: Bounds of the shape factors [-] and the least share of the Wd-weighted mean square the
#: digging component must keep.
SHAPE_FACTOR_BOUNDS = {"low_band": (0.05, 20.0), "high_band": (0.05, 20.0), "digging": (0.2, 5.0)}
MIN_DIGGING_SHARE = 0.5
#: Nelder-Mead settings of the shape fit (on natural-log factors).
SHAPE_SEARCH = {"method": "Nelder-Mead", "xatol": 0.01, "fatol": 1e-4, "max_evaluations": 200}
#: Settings of the frequency-domain optimiser used inside the shape fit.
SPECTRAL_TERMINATION = Termination(max_generations=100, tol=1e-4)
SPECTRAL_SEED = 0


def displacement_ratio_bound(k: float, c: float, mass: float, *, weighting: str = "Wd",
                             band_hz: tuple[float, float] = (1.0, 200.0)) -> tuple[float, float]:
    r"""Least possible f_disp / f_acc of a passive design, whatever the base spectrum.

    For the passive unit (Eq. 1-2) driven by base acceleration with one-sided spectrum G(f),
    :math:`f_{acc}^2 = \int |W T|^2 G\,df` and :math:`f_{disp}^2 = \int |H_r|^2 G\,df`, and
    :math:`|H_r|^2 / |W T|^2 = m^2 / (|W|^2 |4k + j\omega c|^2)`. Hence

    .. math:: \frac{f_{disp}}{f_{acc}} \ge \min_f \frac{m}{|W(f)|\,|4k + j 2\pi f c|}

    over the band the spectrum occupies (above the 1 Hz high-pass of the record pipeline,
    below fs/2).

    Parameters
    ----------
    k, c : float
        Spring stiffness (one of four) [N/m] and damping [N s/m].
    mass : float
        Moving mass [kg].
    weighting : str, default "Wd"
        Weighting of f_acc.
    band_hz : (float, float), default (1, 200)
        Band of the spectrum [Hz].

    Returns
    -------
    ratio : float
        The bound [m / (m/s^2)] = [s^2].
    frequency : float
        Frequency where it is reached [Hz] (a spectrum concentrated there attains it).

    References
    ----------
    .. [1] The study, Eq. 1-2, 28-29.
    """
    f = np.geomspace(band_hz[0], band_hz[1], 20001)
    t, h = passive_unit_response(f, k, c, mass)
    ratio = np.abs(h) / (np.abs(weighting_response(weighting, f)) * np.abs(t))
    i = int(np.argmin(ratio))
    return float(ratio[i]), float(f[i])


@dataclass(frozen=True)
class ExcitationCalibration:
    """Result of :func:`calibrate_excitation`.

    Attributes
    ----------
    parameters : ExcavatorCabinParameters
        The calibrated parameters (status "calibrated", with the calibration record).
    record : Mapping
        The calibration record stored in the parameter file (inputs, fitted factors, results,
        findings).
    """

    parameters: object
    record: Mapping = field(repr=False)


def _passive_case(study: StudyDefinition, direction: str):
    case = study.case("passive", direction)
    paper = study.paper.get("passive", {}).get(direction)
    if not paper:
        raise InputError(f"{study.path}: no [paper.passive.{direction}] values to calibrate against; add them")
    return case, paper


def _scaled_axis(base, axis: str, factors: Mapping[str, float]):
    """`base` with one axis's broadband knots and digging RMS multiplied by shape/amplitude factors."""
    knots = np.asarray(base.knots_hz)
    a = base.axes[axis]
    g = factors.get("amplitude", 1.0)
    band = np.where(knots < LOW_BAND_BELOW_HZ, factors["low_band"],
                    np.where(knots > HIGH_BAND_ABOVE_HZ, factors["high_band"], 1.0))
    psd = tuple(float(v) for v in np.asarray(a.broadband_psd) * band * g ** 2)
    return base.with_axis(axis, broadband_psd=psd, digging_rms=float(a.digging_rms * factors["digging"] * g))


def digging_share(parameters, axis: str, *, weighting: str = "Wd", band_hz=(1.0, 100.0)) -> float:
    """Share of the weighted mean square of one axis that the digging component carries [-].

    From the model spectrum: the digging component's mean square distributed over its
    harmonics as the squares of their amplitude ratios, the broadband PSD integrated over
    `band_hz`, both weighted by |W(f)|^2.
    """
    a = parameters.axes[axis]
    f = np.geomspace(band_hz[0], band_hz[1], 4001)
    w2 = np.abs(weighting_response(weighting, f)) ** 2
    broadband = float(np.trapezoid(parameters.broadband_psd(axis, f) * w2, f))
    ratios = np.array((1.0,) + tuple(a.harmonic_ratios))
    harmonics = parameters.digging_frequency_hz * np.arange(1, ratios.size + 1)
    hw2 = np.abs(weighting_response(weighting, harmonics)) ** 2
    digging = a.digging_rms ** 2 * float(np.sum(ratios ** 2 * hw2) / np.sum(ratios ** 2))
    return digging / (digging + broadband) if digging + broadband > 0 else 0.0


def excitation_shape_loss(base, direction: str, factors: Mapping[str, float], *, study: StudyDefinition,
                          seed: int, duration_s: float = 162.0, fs: float = 400.0, optima: list | None = None) -> float:
    """Misfit of a spectral shape: where the passive optimum lands and the displacement ratio.

    The record of `base` with the shape `factors` (``low_band``, ``high_band``, ``digging``)
    applied to the direction's axis is generated; on the spectrum of its T-second window the
    passive unit's Eq. 27 optimum (x*) is found in the frequency domain, and

        loss = ln^2(k*/k_paper) + ln^2(c*/c_paper) + ln^2(rho / rho_paper),

    rho = f_disp / f_acc at the paper's passive optimum. A shape whose digging component
    keeps less than :data:`MIN_DIGGING_SHARE` of the Wd-weighted mean square is penalised.
    If `optima` is a list, the frequency-domain optimum (k*, c*) is appended to it.

    Returns
    -------
    float
        The loss [-] (0 for a perfect fit).
    """
    from ..excitation import excavator_cabin

    direction_def = study.directions[direction]
    axis = direction_def.record_axis
    case, paper = _passive_case(study, direction)
    k_p, c_p = float(paper["k"]), float(paper["c"])
    ratio_p = paper["rms_relative_displacement_m"] / paper["weighted_rms_acceleration_m_s2"]
    trial = _scaled_axis(base, axis, factors)
    window = excavator_cabin(seed, duration_s=duration_s, fs=fs, parameters=trial).axis(axis).window(
        study.window_start_s, study.integration_time_s)
    metrics = SpectralPassiveMetrics(direction_def.mass_kg, window.acceleration, fs, study.weighting)
    problem = Problem(case.variables, metrics, weight=study.weight)
    opt = minimize(problem, termination=SPECTRAL_TERMINATION, seed=SPECTRAL_SEED, progress=False)
    if optima is not None:
        optima.append((float(opt.x[0]), float(opt.x[1]), "k" in opt.at_bound))
    a, d = metrics({"k": np.array([k_p]), "c": np.array([c_p])})
    loss = (math.log(opt.x[0] / k_p) ** 2 + math.log(opt.x[1] / c_p) ** 2
            + math.log(float(d[0] / a[0]) / ratio_p) ** 2)
    share = digging_share(trial, axis, weighting=study.weighting)
    if share < MIN_DIGGING_SHARE:  # keep the digging line dominant: a steep, smooth penalty
        loss += 100.0 * (MIN_DIGGING_SHARE - share) ** 2 + 1.0
    return float(loss)


def amplitude_factor(shaped, direction: str, *, study: StudyDefinition, seed: int, duration_s: float = 162.0,
                     fs: float = 400.0) -> float:
    """Factor g of one axis (digging RMS x g, broadband PSD x g^2) that makes the time-domain f_acc
    of the paper's passive optimum equal to the paper's (exact in one step: the unit is linear)."""
    d = study.directions[direction]
    _, paper = _passive_case(study, direction)
    a, _ = _passive_metrics_at(shaped, d.record_axis, d.mass_kg, float(paper["k"]), float(paper["c"]), study,
                               seed, duration_s, fs)
    return float(paper["weighted_rms_acceleration_m_s2"] / a)


def calibrate_excitation(base_parameters=None, *, study: StudyDefinition | None = None, seed: int | None = None,
                         duration_s: float = 162.0, fs: float = 400.0, progress=None) -> ExcitationCalibration:
    """Fit the synthetic cabin record's spectral shape and levels to the study (SPEC 4).

    Parameters
    ----------
    base_parameters : ExcavatorCabinParameters, optional
        The set the factors apply to. Default: the base recorded in the embedded file's
        calibration (so a rerun starts from the same point), or the embedded file itself if
        it is uncalibrated.
    study : StudyDefinition, optional
        Masses, intervals, T, w, window and the paper's passive row; default the packaged study.
    seed : int, optional
        Seed of the record; default the embedded record's.
    duration_s, fs : float
        Record length [s] and sampling rate [1/s] (the study's: 162 s, 400 samples/s).
    progress : callable, optional
        ``progress(message)`` called with one line per step.

    Returns
    -------
    ExcitationCalibration
    """
    from scipy.optimize import minimize as scipy_minimize

    from ..excitation import DEFAULT_SEED, ExcavatorCabinParameters, excavator_cabin, load_cabin_parameters

    say = progress or (lambda message: None)
    study = load_study() if study is None else study
    seed = DEFAULT_SEED if seed is None else int(seed)
    if base_parameters is None:
        current = load_cabin_parameters()
        stored = (current.calibration or {}).get("inputs", {}).get("base_parameters")
        base_parameters = ExcavatorCabinParameters.from_dict(stored) if stored else current
    base = base_parameters
    T, start = study.integration_time_s, study.window_start_s
    names = ("low_band", "high_band", "digging")
    bounds = [tuple(math.log(b) for b in SHAPE_FACTOR_BOUNDS[n]) for n in names]
    started = time.perf_counter()

    fitted: dict[str, dict] = {}
    results: dict[str, dict] = {}
    parameters = base
    for direction in study.directions.values():
        axis = direction.record_axis
        optima: list = []

        def shape_loss(q, direction=direction, optima=optima):
            return excitation_shape_loss(base, direction.name, dict(zip(names, np.exp(q))), study=study, seed=seed,
                                         duration_s=duration_s, fs=fs, optima=optima)

        say(f"{axis}: fitting the spectral shape (frequency domain, Nelder-Mead)")
        fit = scipy_minimize(shape_loss, np.zeros(len(names)), method="Nelder-Mead", bounds=bounds,
                             options={"xatol": SHAPE_SEARCH["xatol"], "fatol": SHAPE_SEARCH["fatol"],
                                      "maxfev": SHAPE_SEARCH["max_evaluations"]})
        factors = {n: float(v) for n, v in zip(names, np.exp(fit.x))}

        # Amplitude: the passive unit is linear, so one factor makes the time-domain f_acc
        # at the paper's optimum equal to the paper's.
        say(f"{axis}: fitting the amplitude (time domain)")
        factors["amplitude"] = amplitude_factor(_scaled_axis(base, axis, factors), direction.name, study=study,
                                                seed=seed, duration_s=duration_s, fs=fs)
        parameters = _scaled_axis(parameters, axis, factors)
        fitted[axis] = {**factors, "shape_evaluations": len(optima), "shape_loss": float(fit.fun),
                        "shapes_with_stiffness_on_the_lower_bound": sum(1 for _, _, pinned in optima if pinned),
                        "largest_optimum_stiffness_tried": max(k for k, _, _ in optima)}

    # Verification on the calibrated record, in the time domain: the passive row at the
    # paper's optimum and the optimiser's own optimum.
    from .reproduction import optimise_case

    record = excavator_cabin(seed, duration_s=duration_s, fs=fs, parameters=parameters)
    for direction in study.directions.values():
        axis = direction.record_axis
        case, paper = _passive_case(study, direction.name)
        k_p, c_p = float(paper["k"]), float(paper["c"])
        say(f"{axis}: verifying (time-domain optimisation of the passive case)")
        a, d = _passive_metrics_at(parameters, axis, direction.mass_kg, k_p, c_p, study, seed, duration_s, fs,
                                   record=record)
        opt = optimise_case(study, case, record, seed=0, progress=False)
        bound, f_bound = displacement_ratio_bound(k_p, c_p, direction.mass_kg, weighting=study.weighting)
        a_p, d_p = paper["weighted_rms_acceleration_m_s2"], paper["rms_relative_displacement_m"]
        results[axis] = {
            "at_paper_optimum": {
                "k": k_p, "c": c_p,
                "weighted_rms_acceleration_m_s2": a, "rms_relative_displacement_m": d,
                "error_percent": {"weighted_rms_acceleration": 100 * (a / a_p - 1),
                                  "rms_relative_displacement": 100 * (d / d_p - 1)},
            },
            "optimiser_optimum": {
                **opt.parameters,
                "error_percent": {n: 100 * (v / float(paper[n]) - 1) for n, v in opt.parameters.items()},
                "at_bound": list(opt.at_bound),
                "evaluations": int(opt.nfev),
                "seed": int(opt.seed),
            },
            "displacement_ratio": {
                "paper": d_p / a_p, "ours": d / a, "least_possible": bound, "least_possible_at_hz": f_bound,
            },
            "digging_share_of_weighted_mean_square": digging_share(parameters, axis, weighting=study.weighting),
        }

    calibration = {
        "command": EXCITATION_COMMAND,
        "method": ("per axis: shape factors (broadband below 1.9 Hz, broadband above 3.5 Hz, digging RMS) by "
                   "Nelder-Mead on the frequency-domain Eq. 27 optimum of the passive unit and the ratio "
                   "f_disp/f_acc at the paper's optimum, digging share of the Wd-weighted mean square >= 0.5; "
                   "then one amplitude factor from the time-domain f_acc at the paper's passive optimum"),
        "targets": {
            "source": study.paper.get("citation", study.citation),
            "passive": {d: dict(study.paper["passive"][d]) for d in study.directions},
            "row_tolerance_percent": ROW_TOLERANCE_PERCENT,
            "optimum_tolerance_percent": OPTIMUM_TOLERANCE_PERCENT,
        },
        "inputs": {
            "seed": seed, "duration_s": duration_s, "fs": fs,
            "integration_time_s": T, "window_start_s": start, "weight": study.weight,
            "weighting": study.weighting,
            "masses_kg": {d.name: d.mass_kg for d in study.directions.values()},
            "intervals": {d: {v.name: [v.lower, v.upper] for v in study.case("passive", d).variables}
                          for d in study.directions},
            "shape_factor_bounds": {n: list(SHAPE_FACTOR_BOUNDS[n]) for n in names},
            "low_band_below_hz": LOW_BAND_BELOW_HZ, "high_band_above_hz": HIGH_BAND_ABOVE_HZ,
            "min_digging_share": MIN_DIGGING_SHARE,
            "shape_search": dict(SHAPE_SEARCH),
            "spectral_optimiser": {"seed": SPECTRAL_SEED, "max_generations": SPECTRAL_TERMINATION.max_generations,
                                   "tol": SPECTRAL_TERMINATION.tol},
            "base_parameters": base.to_dict(),
        },
        "fitted": fitted,
        "results": results,
        "findings": _excitation_findings(results, fitted),
        "elapsed_s": round(time.perf_counter() - started, 1),
    }
    description = (
        "Synthetic cabin-floor vibration under the operator's seat of the bucket-wheel excavator SchRs 1320 "
        "(stand-in for the study's non-public field record: 400 samples/s, 162 s). Digging line at 2.418 Hz with "
        "harmonics over broadband machine vibration; see platform_suspension.excitation.synthetic for the model. "
        f"Calibrated by `{EXCITATION_COMMAND}` to the study's passive row (see 'calibration'): at the paper's "
        "passive optimum the weighted RMS acceleration is the paper's in x and y; the RMS relative displacement "
        "is about 30-40 % above the paper's because no spectrum can bring it closer: for the passive unit "
        "f_disp / f_acc >= min_f m / (|Wd(f)| |4k + j 2 pi f c|), and the paper's ratio lies below that bound "
        "(calibration.results.*.displacement_ratio)."
    )
    from dataclasses import replace

    calibrated = replace(parameters, status="calibrated", description=description, calibration=calibration)
    return ExcitationCalibration(parameters=calibrated, record=calibration)


def _passive_metrics_at(parameters, axis, mass, k, c, study, seed, duration_s, fs, record=None):
    """Time-domain f_acc, f_disp of a passive design on the record of `parameters`."""
    from ..excitation import excavator_cabin
    from ..simulation import simulate_batch
    from ..models import Passive

    if record is None:
        record = excavator_cabin(seed, duration_s=duration_s, fs=fs, parameters=parameters)
    m = simulate_batch(Passive(k, c), {"k": np.array([k])}, mass, record.axis(axis), study.integration_time_s,
                       start=study.window_start_s, weighting=study.weighting)
    return float(m.weighted_rms_acceleration[0]), float(m.rms_relative_displacement[0])


def _excitation_findings(results: Mapping, fitted: Mapping) -> str:
    parts = []
    for axis, r in results.items():
        ratio = r["displacement_ratio"]
        err = r["at_paper_optimum"]["error_percent"]
        opt = r["optimiser_optimum"]
        parts.append(
            f"{axis}: weighted RMS acceleration {err['weighted_rms_acceleration']:+.1f} %, RMS relative displacement "
            f"{err['rms_relative_displacement']:+.1f} % at the paper's passive optimum; the displacement cannot come "
            f"closer because f_disp/f_acc >= {ratio['least_possible']:.5f} s^2 for any spectrum "
            f"(at {ratio['least_possible_at_hz']:.2f} Hz) while the paper's ratio is {ratio['paper']:.5f} s^2. "
            f"Optimiser optimum k = {opt['k']:.1f} N/m ({opt['error_percent']['k']:+.1f} %), "
            f"c = {opt['c']:.1f} N s/m ({opt['error_percent']['c']:+.1f} %)"
            + (f", on the bound of {', '.join(opt['at_bound'])}." if opt["at_bound"] else ".")
            + f" Of the {fitted[axis]['shape_evaluations']} spectral shapes the fit tried, "
              f"{fitted[axis]['shapes_with_stiffness_on_the_lower_bound']} put the Eq. 27 optimum on the lower "
              f"stiffness bound (largest optimum stiffness {fitted[axis]['largest_optimum_stiffness_tried']:.1f} N/m)."
        )
    parts.append(
        "With w = 0.9 and midpoint nominals a softer spring lowers f_op faster than the travel it costs raises it, "
        "so with a digging-dominated spectrum the passive optimum sits on the 3000 N/m bound; the shape fit matches "
        "the optimum damping instead, and the amplitude the row's weighted acceleration."
    )
    return " ".join(parts)


def write_excitation_calibration(calibration: ExcitationCalibration, path=None) -> str:
    """Write the calibrated parameters over the embedded file (atomically); return the path."""
    from .._io import write_json_atomic
    from ..excitation.synthetic import default_parameters_path

    target = default_parameters_path() if path is None else path
    write_json_atomic(target, calibration.parameters.to_dict())
    return str(target)


# --------------------------------------------------------------------------- MR dampers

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
    from .reproduction import optimise_case

    if passive is None:
        passive = optimise_case(study, study.case("passive", direction), record, seed=seed, progress=False)
    pset = PARENT_SETS[direction] if parameter_set is None else parameter_set
    mr = optimise_case(study, study.case("mr", direction), record, seed=seed, progress=False,
                       parameter_set=pset, force_scale=force_scale)
    improvement = 100.0 * (1.0 - mr.weighted_rms_acceleration / passive.weighted_rms_acceleration)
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
    from .reproduction import default_record, excitation_summary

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
        "passive_weighted_rms_acceleration_m_s2": passive.weighted_rms_acceleration,
        "mr_weighted_rms_acceleration_m_s2": mr.weighted_rms_acceleration,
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
    """The TOML text of a calibrated damper set (format of ``suspensions/parameter_sets``)."""
    parent = calibration.parent
    lines = [
        f"# Calibrated force size of the {parent} set for the study's MR case in {calibration.direction}.",
        f"# Written by `{DAMPERS_COMMAND}`; rerun it to reproduce. The parent set's hysteresis shape is kept:",
        "# every force coefficient is multiplied by force_scale.",
        "",
        f"name = {_toml(calibration.set_name)}",
        'status = "calibrated"',
        f"derived_from = {_toml(parent)}",
        f"force_scale = {_toml(calibration.force_scale)}",
        "notes = " + _toml(
            f"Force-size factor fitted so that the optimised MR suspension improves on the optimised passive one by "
            f"{calibration.improvement_percent:.2f} % (the study: {calibration.target_percent:g} %) on the default "
            f"excitation; the parent's values stay usable under its own name."),
        "",
        "[calibration]",
    ]
    for key, value in calibration.record.items():
        lines.append(f"{key} = {_toml(value)}")
    return "\n".join(lines) + "\n"


def write_damper_set(calibration: DamperCalibration, path=None) -> str:
    """Write the calibrated set into ``suspensions/data`` (atomically); return the path."""
    from .._io import write_text_atomic
    from ..models import DATA_DIR

    target = DATA_DIR / f"{calibration.set_name}.toml" if path is None else path
    write_text_atomic(target, damper_set_text(calibration))
    return str(target)


def _toml(value) -> str:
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
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    raise InputError(f"cannot store a {type(value).__name__} in a parameter file")
