"""The plate variant of the study: definition, joint problem, reproduction and comparison."""

import dataclasses
import json

import numpy as np
import pytest

from platform_suspension.errors import InputError
from platform_suspension.excitation import excavator_cabin
from platform_suspension.optimization import DifferentialEvolution, Termination
from platform_suspension.simulation.plate import simulate_plate
from platform_suspension.study import load_study
from platform_suspension.study.plate_3dof import (
    compare_platforms,
    direction_view,
    load_plate_study,
    plate_problem,
    plate_study,
    reproduce_plate_3dof,
)
from platform_suspension.study.reproduction import CaseResult, StudyResult, TotalValue


def test_plate_study_takes_the_two_unit_settings_and_the_plate_mass():
    plate, base = load_plate_study(), load_study()
    d = plate.definition
    assert d.variant == "plate-3dof"
    assert (d.weight, d.integration_time_s, d.window_start_s, d.weighting) == (
        base.weight, base.integration_time_s, base.window_start_s, base.weighting)
    assert d.cases == base.cases  # same suspension models and intervals
    assert {a: dr.mass_kg for a, dr in d.directions.items()} == {"x": plate.geometry.mass, "y": plate.geometry.mass}
    assert plate.base == base


def test_joint_problem_has_both_directions_intervals():
    plate = load_plate_study()
    problem = plate_problem(plate, "mr", excavator_cabin(duration_s=40.0))
    assert problem.names == ("k_x", "command_x", "k_y", "command_y")
    base = plate.base
    expected = [(v.lower, v.upper) for axis in "xy" for v in base.case("mr", axis).variables]
    assert list(zip(problem.lower, problem.upper)) == expected
    assert [v.unit for v in problem.variables] == ["N/m", "V", "N/m", "A"]


def test_joint_metrics_are_total_value_and_resultant_travel():
    plate = load_plate_study()
    short = plate_study(dataclasses.replace(plate.base, integration_time_s=2.0, window_start_s=1.0), plate.geometry)
    record = excavator_cabin(duration_s=8.0)
    problem = plate_problem(short, "passive", record)
    f_acc, f_disp = problem.metrics(problem.designs(problem.midpoint))
    template = problem.metrics.template
    m = simulate_plate(template.replace(**dict(zip(problem.names, problem.midpoint))), record, 2.0, start=1.0).metrics()
    assert f_acc[0] == pytest.approx(np.hypot(m.weighted_rms_acceleration_x, m.weighted_rms_acceleration_y), rel=1e-14)
    assert f_disp[0] == pytest.approx(np.hypot(m.rms_relative_displacement_x, m.rms_relative_displacement_y), rel=1e-14)


def _case(suspension, direction, a_w, d, rotation=None):
    from platform_suspension.study.plate_3dof import PlateCaseResult

    cls, extra = (CaseResult, {}) if rotation is None else (PlateCaseResult, {"rotation_rms_rad": rotation})
    return cls(suspension, direction, suspension, {"k": 1.0}, {}, d, a_w, 0.0, None, **extra)


def _result(variant, values, rotation=None):
    cases = tuple(_case(s, ax, a, d, rotation) for s, per in values.items() for ax, (a, d) in per.items())
    totals = tuple(TotalValue(s, float(np.hypot(per["x"][0], per["y"][0])), "c") for s, per in values.items())
    return StudyResult(variant, {}, 0.9, 20.0, cases, totals, 0, None, None)


def test_comparison_numbers():
    two = _result("two-unit", {"passive": {"x": (0.3, 0.003), "y": (0.4, 0.004)}})
    plate = _result("plate-3dof", {"passive": {"x": (0.3, 0.006), "y": (0.3, 0.008)}}, rotation=1e-3)
    row = compare_platforms(two, plate).row("passive")
    assert row.a_v_two_unit_m_s2 == pytest.approx(0.5)
    assert row.a_v_change_percent == pytest.approx(100 * (np.hypot(0.3, 0.3) / 0.5 - 1))
    assert row.travel_two_unit_m == pytest.approx(0.005) and row.travel_plate_m == pytest.approx(0.010)
    assert row.travel_change_percent == pytest.approx(100.0)
    assert row.better == "plate-3dof" and row.rotation_rms_rad == 1e-3
    with pytest.raises(InputError, match="no suspension 'mr'"):
        compare_platforms(two, plate).row("mr")


def test_direction_view_splits_the_joint_optimum():
    from platform_suspension.optimization import OptimizationResult

    joint = OptimizationResult(
        x=np.array([3000.0, 500.0, 4000.0, 2500.0]), fun=0.8, nfev=10, nit=2, success=True, message="",
        variables=("k_x", "c_x", "k_y", "c_y"), units=("N/m", "N s/m", "N/m", "N s/m"),
        lower=np.array([3000.0, 200, 3000, 200]), upper=np.array([6000.0, 2500, 6000, 2500]),
        weighted_rms_acceleration=0.4, rms_relative_displacement=0.004,
        nominal_x=np.array([4500.0, 1350, 4500, 1350]), nominal_weighted_rms_acceleration=0.5,
        nominal_rms_relative_displacement=0.005, weight=0.9, history=np.array([1.0, 0.8]), seed=0, polished=False)
    y = direction_view(joint, "y")
    assert y.parameters == {"k": 4000.0, "c": 2500.0}
    assert y.at_bound == ("c",) and direction_view(joint, "x").at_bound == ("k",)
    assert y.fun == joint.fun and y.nfev == joint.nfev


@pytest.fixture(scope="module")
def small_reproduction():
    """A reproduction with a short window and a tiny optimiser (numbers are not the study's)."""
    plate = load_plate_study()
    short = plate_study(dataclasses.replace(plate.base, integration_time_s=3.0, window_start_s=2.0), plate.geometry)
    record = excavator_cabin(duration_s=10.0)
    kw = dict(seed=3, progress=False, study=short, compare=False,
              algorithm=DifferentialEvolution(population_size=5, polish=False),
              termination=Termination(max_generations=2))
    return reproduce_plate_3dof(record, **kw), (record, kw)


def test_reproduction_table_and_json(small_reproduction):
    result, _ = small_reproduction
    doc = json.loads(json.dumps(result.to_dict()))
    assert doc["variant"] == "plate-3dof"
    assert [(c["suspension"], c["direction"]) for c in doc["cases"]] == [
        (s, a) for s in ("passive", "skyhook", "mr") for a in ("x", "y")]
    for name, totals in zip(("passive", "skyhook", "mr"), doc["total_values"]):
        x, y = (c for c in doc["cases"] if c["suspension"] == name)
        assert x["rotation_rms_rad"] == y["rotation_rms_rad"] > 0
        assert totals["a_v_m_s2"] == pytest.approx(np.hypot(x["weighted_rms_acceleration_m_s2"],
                                                            y["weighted_rms_acceleration_m_s2"]), rel=1e-12)
        plate = doc["plate"]["suspensions"][name]
        assert plate["total_value_m_s2"] == pytest.approx(totals["a_v_m_s2"], rel=1e-12)
        assert plate["rms_travel_m"] == pytest.approx(np.hypot(x["rms_relative_displacement_m"],
                                                               y["rms_relative_displacement_m"]), rel=1e-12)
        if name != "passive":
            p = next(c for c in doc["cases"] if c["suspension"] == "passive" and c["direction"] == "x")
            assert x["improvement_percent"] == pytest.approx(
                100 * (1 - x["weighted_rms_acceleration_m_s2"] / p["weighted_rms_acceleration_m_s2"]))
    assert doc["comparison"] is None
    assert len(result.extra_tables()) == 1


def test_reproduction_is_deterministic(small_reproduction):
    result, (record, kw) = small_reproduction
    again = reproduce_plate_3dof(record, **kw)
    assert json.dumps(again.to_dict()) == json.dumps(result.to_dict())


def test_reproduction_needs_x_and_y():
    from platform_suspension.excitation import from_arrays

    with pytest.raises(InputError, match="has no y axis"):
        reproduce_plate_3dof(from_arrays(400.0, x=np.zeros(4000)), compare=False)
