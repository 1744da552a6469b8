"""Calibration of the synthetic cabin record to the study (SPEC 4).

A command anyone can rerun (``platform-suspension calibrate excitation``); it stores its result
as data together with its inputs (targets, seeds, intervals, tolerances, number of
evaluations, the command that made it).

The embedded record (:func:`platform_suspension.excitation.excavator_cabin`) is fitted per
axis in two steps, on the realised record (its seed and its T-second window):

1. *Shape* - three factors: the broadband level below 1.9 Hz (the content just above the
   1 Hz high-pass, which makes a soft spring cost travel), the broadband level above 3.5 Hz,
   and the digging-line RMS. They are chosen (Nelder-Mead on log-factors) so that the
   Eq. 27 optimum of the passive unit lands as near as possible to the paper's passive
   optimum and the ratio f_disp / f_acc at the paper's optimum is as near as possible to
   the paper's. The optimum location does not depend on the amplitude (Eq. 27 is
   normalised), so this step runs in the frequency domain
   (:mod:`platform_suspension.study.spectral`) on the window's spectrum, in
   milliseconds per design. The digging component must keep at least half of the
   Wd-weighted mean square (the digging frequency dominates the study's record).
2. *Amplitude* - one factor per axis (digging RMS x g, broadband PSD x g^2) so that the
   time-domain simulation of the paper's passive optimum gives the paper's weighted RMS
   acceleration. The passive unit is linear, so one step is exact.

What cannot be matched is stated with its evidence (:func:`displacement_ratio_bound`): for
the passive unit f_disp / f_acc >= min_f m / (|W_d(f)| |4k + j 2 pi f c|) whatever the
spectrum, and at the paper's passive optimum that bound exceeds the paper's ratio.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from ..errors import InputError
from ..iso2631.weightings import weighting_response
from ..optimization import Problem, Termination, WeightedSum, minimize
from .spectral import SpectralPassiveMetrics, displacement_ratio_bound
from .definition import StudyDefinition, load_study

#: Command line that produces the calibration (recorded with it).
EXCITATION_COMMAND = "platform-suspension calibrate excitation"

#: Targets and tolerances of SPEC 4.
ROW_TOLERANCE_PERCENT = 5.0
OPTIMUM_TOLERANCE_PERCENT = 10.0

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


def scaled_axis(base, axis: str, factors: Mapping[str, float]):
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
    trial = scaled_axis(base, axis, factors)
    window = excavator_cabin(seed, duration_s=duration_s, fs=fs, parameters=trial).axis(axis).window(
        study.window_start_s, study.integration_time_s)
    metrics = SpectralPassiveMetrics(direction_def.mass_kg, window.acceleration, fs, study.weighting)
    problem = Problem(case.variables, metrics, objectives=metrics.objectives)
    opt = minimize(problem, termination=SPECTRAL_TERMINATION, scalarization=WeightedSum(study.weight),
                   seed=SPECTRAL_SEED)
    if optima is not None:
        optima.append((float(opt.x[0]), float(opt.x[1]), "k" in opt.at_bound))
    m = metrics({"k": np.array([k_p]), "c": np.array([c_p])})
    a, d = m["f_acc"], m["f_disp"]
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
        factors["amplitude"] = amplitude_factor(scaled_axis(base, axis, factors), direction.name, study=study,
                                                seed=seed, duration_s=duration_s, fs=fs)
        parameters = scaled_axis(parameters, axis, factors)
        fitted[axis] = {**factors, "shape_evaluations": len(optima), "shape_loss": float(fit.fun),
                        "shapes_with_stiffness_on_the_lower_bound": sum(1 for _, _, pinned in optima if pinned),
                        "largest_optimum_stiffness_tried": max(k for k, _, _ in optima)}

    # Verification on the calibrated record, in the time domain: the passive row at the
    # paper's optimum and the optimiser's own optimum.
    from .driver import optimise_case

    record = excavator_cabin(seed, duration_s=duration_s, fs=fs, parameters=parameters)
    for direction in study.directions.values():
        axis = direction.record_axis
        case, paper = _passive_case(study, direction.name)
        k_p, c_p = float(paper["k"]), float(paper["c"])
        say(f"{axis}: verifying (time-domain optimisation of the passive case)")
        a, d = _passive_metrics_at(parameters, axis, direction.mass_kg, k_p, c_p, study, seed, duration_s, fs,
                                   record=record)
        opt = optimise_case(study, "passive", direction.name, record, seed=0)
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
