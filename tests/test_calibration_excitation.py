"""The stored calibration of the synthetic cabin record (SPEC 4): what it achieves and why it stops there."""

import math

import numpy as np
import pytest

from platform_suspension.excitation import ExcavatorCabinParameters, excavator_cabin, load_cabin_parameters
from platform_suspension.study.spectral import displacement_ratio_bound, passive_unit_spectral_metrics
from platform_suspension.simulation import simulate_batch
from platform_suspension.study import load_study
from platform_suspension.study.calibration_excitation import (
    EXCITATION_COMMAND, amplitude_factor, excitation_shape_loss, scaled_axis)

STUDY = load_study()
PARAMS = load_cabin_parameters()
CAL = PARAMS.calibration
BASE = ExcavatorCabinParameters.from_dict(CAL["inputs"]["base_parameters"])
#: Shown when a stored value no longer matches a recomputation (to 1e-6, far below any tolerance of the
#: calibration, far above floating-point reordering): the code changed since the calibration.
STALE = "the stored calibration does not match the code any more; rerun `platform-suspension calibrate all`"


def test_stored_calibration_records_the_inputs_of_the_current_study():
    """The stored inputs are those the packaged study file states today (else: recalibrate)."""
    assert PARAMS.status == "calibrated" and CAL["command"] == EXCITATION_COMMAND
    inputs = CAL["inputs"]
    assert inputs["seed"] == 1320
    assert (inputs["integration_time_s"], inputs["window_start_s"], inputs["weight"], inputs["weighting"]) == (
        STUDY.integration_time_s, STUDY.window_start_s, STUDY.weight, STUDY.weighting), STALE
    for d in "xy":
        assert inputs["masses_kg"][d] == STUDY.directions[d].mass_kg, STALE
        assert inputs["intervals"][d] == {v.name: [v.lower, v.upper] for v in STUDY.case("passive", d).variables}, STALE
        assert CAL["targets"]["passive"][d] == {k: v for k, v in STUDY.paper["passive"][d].items()}, STALE
    assert CAL["targets"]["row_tolerance_percent"] == 5.0 and CAL["targets"]["optimum_tolerance_percent"] == 10.0
    for axis in "xy":
        assert CAL["fitted"][axis]["shape_evaluations"] > 0
        assert CAL["results"][axis]["optimiser_optimum"]["evaluations"] > 0
    assert BASE.status == "uncalibrated"


def test_stored_parameters_are_the_base_times_the_stored_factors():
    rebuilt = BASE
    for axis in "xy":
        rebuilt = scaled_axis(rebuilt, axis, CAL["fitted"][axis])
    for axis in "xy":
        a, b = rebuilt.axes[axis], PARAMS.axes[axis]
        assert a.digging_rms == pytest.approx(b.digging_rms, rel=1e-12)
        np.testing.assert_allclose(a.broadband_psd, b.broadband_psd, rtol=1e-12)


@pytest.mark.parametrize("direction", ["x", "y"])
def test_default_record_reproduces_the_papers_passive_acceleration_at_the_papers_optimum(direction):
    paper = STUDY.paper["passive"][direction]
    mass = STUDY.directions[direction].mass_kg
    record = excavator_cabin()
    from platform_suspension.models import Passive

    m = simulate_batch(Passive(paper["k"], paper["c"]), {"k": np.array([paper["k"]])}, mass,
                       record.axis(direction), STUDY.integration_time_s, start=STUDY.window_start_s)
    a, d = float(m.weighted_rms_acceleration[0]), float(m.rms_relative_displacement[0])
    assert a == pytest.approx(paper["weighted_rms_acceleration_m_s2"], rel=0.05)
    stored = CAL["results"][direction]["at_paper_optimum"]
    assert a == pytest.approx(stored["weighted_rms_acceleration_m_s2"], rel=1e-6), STALE
    assert d == pytest.approx(stored["rms_relative_displacement_m"], rel=1e-6), STALE
    # The displacement misses the paper's by what the bound below forces, not more (within 3 %).
    bound, _ = displacement_ratio_bound(paper["k"], paper["c"], mass)
    assert d / a >= bound
    assert d / a <= 1.03 * bound


@pytest.mark.parametrize("direction", ["x", "y"])
def test_no_spectrum_reaches_the_papers_displacement_to_acceleration_ratio(direction):
    """Independent check of the bound: random spectra never go below it; the paper's ratio is below it."""
    paper = STUDY.paper["passive"][direction]
    mass = STUDY.directions[direction].mass_kg
    bound, f_min = displacement_ratio_bound(paper["k"], paper["c"], mass)
    rng = np.random.default_rng(7)
    f = np.geomspace(1.0, 200.0, 400)
    power = rng.exponential(size=(200, f.size)) * rng.random((200, 1)) ** 8 * np.exp(-rng.random((200, 1)) * f / 5)
    for p in power:
        a, d = passive_unit_spectral_metrics([paper["k"]], [paper["c"]], mass, f, p)
        assert d[0] / a[0] >= bound * (1 - 1e-9)
    # A spectrum concentrated at f_min attains it, and the paper's ratio lies 25 % or more below.
    a, d = passive_unit_spectral_metrics([paper["k"]], [paper["c"]], mass, [f_min], [1.0])
    assert d[0] / a[0] == pytest.approx(bound, rel=1e-6)
    assert paper["rms_relative_displacement_m"] / paper["weighted_rms_acceleration_m_s2"] < 0.8 * bound


@pytest.mark.parametrize("direction", ["x", "y"])
def test_amplitude_step_reruns_to_the_stored_factor(direction):
    shape = {k: CAL["fitted"][direction][k] for k in ("low_band", "high_band", "digging")}
    g = amplitude_factor(scaled_axis(BASE, direction, shape), direction, study=STUDY, seed=CAL["inputs"]["seed"])
    assert g == pytest.approx(CAL["fitted"][direction]["amplitude"], rel=1e-6), STALE


def test_stored_shape_is_a_minimum_of_the_shape_loss_within_the_search_tolerance():
    direction = "x"
    shape = {k: CAL["fitted"][direction][k] for k in ("low_band", "high_band", "digging")}
    kwargs = {"study": STUDY, "seed": CAL["inputs"]["seed"]}
    best = excitation_shape_loss(BASE, direction, shape, **kwargs)
    assert best == pytest.approx(CAL["fitted"][direction]["shape_loss"], rel=1e-6), STALE
    fatol = CAL["inputs"]["shape_search"]["fatol"]
    for name in shape:
        for factor in (0.85, 1.15):
            trial = excitation_shape_loss(BASE, direction, {**shape, name: shape[name] * factor}, **kwargs)
            assert trial >= best - fatol


@pytest.mark.parametrize("direction", ["x", "y"])
def test_passive_row_recomputed_on_the_calibrated_record_is_the_stored_one(direction, default_record):
    """Re-derived: the passive optimisation on the stored calibrated record gives the stored optimum.

    Then what the shape fit achieves (c within 10 % of the paper's) and what it cannot (k: the
    soft bound wins) are checked on the recomputed optimum, not on the stored numbers.
    """
    from platform_suspension.study import optimise_case

    stored = CAL["results"][direction]["optimiser_optimum"]
    opt = optimise_case(STUDY, "passive", direction, default_record, seed=stored["seed"])
    assert opt.parameters["k"] == pytest.approx(stored["k"], rel=1e-6), STALE
    assert opt.parameters["c"] == pytest.approx(stored["c"], rel=1e-6), STALE
    assert opt.nfev == stored["evaluations"], STALE
    paper = STUDY.paper["passive"][direction]
    assert abs(opt.parameters["c"] / paper["c"] - 1) < 0.10
    assert opt.parameters["k"] == pytest.approx(3000.0) and opt.at_bound == ("k",)
    assert CAL["results"][direction]["digging_share_of_weighted_mean_square"] >= 0.5
    assert math.isfinite(CAL["fitted"][direction]["shape_loss"])


@pytest.mark.slow
def test_rerunning_the_excitation_calibration_lands_on_the_stored_factors():
    """The whole calibration (shape fit and amplitude, about 20 s of CPU), rerun."""
    from platform_suspension.study.calibration_excitation import calibrate_excitation

    cal = calibrate_excitation()
    for axis in "xy":
        for key in ("low_band", "high_band", "digging", "amplitude"):
            assert cal.record["fitted"][axis][key] == pytest.approx(CAL["fitted"][axis][key], rel=1e-9), STALE
