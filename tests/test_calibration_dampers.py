"""The stored force-size calibration of the MR dampers (SPEC 3)."""

import pytest

from platform_suspension.study import default_record, load_study
from platform_suspension.study.calibration_dampers import CALIBRATED_SETS, DAMPERS_COMMAND, PARENT_SETS, mr_improvement
from platform_suspension.models import DEFAULT_BOUC_WEN_SET, DEFAULT_LUGRE_SET, MRBoucWen, MRLuGre, load_parameter_set


#: Shown when a stored value no longer matches a recomputation: the code changed since the calibration.
STALE = "the stored calibration does not match the code any more; rerun `platform-suspension calibrate dampers`"


def test_defaults_point_to_the_calibrated_sets_and_the_parents_stay_usable():
    assert DEFAULT_BOUC_WEN_SET == CALIBRATED_SETS["x"] and DEFAULT_LUGRE_SET == CALIBRATED_SETS["y"]
    assert MRBoucWen(3000.0, 1.0).parameter_set.name == CALIBRATED_SETS["x"]
    assert MRLuGre(3000.0, 1.0).parameter_set.name == CALIBRATED_SETS["y"]
    assert load_parameter_set(PARENT_SETS["x"]).status == "published"
    assert load_parameter_set(PARENT_SETS["y"]).status == "assumed"
    for direction in "xy":
        s = load_parameter_set(CALIBRATED_SETS[direction])
        assert s.status == "calibrated" and s.derived_from == PARENT_SETS[direction]
        assert s.calibration["command"] == DAMPERS_COMMAND and s.calibration["direction"] == direction
        parent = load_parameter_set(PARENT_SETS[direction])
        assert dict(s.parameters) == dict(parent.parameters)  # the shape is the parent's
        assert 0 < s.force_scale < 1.5


@pytest.mark.slow
@pytest.mark.parametrize("direction", ["x", "y"])
def test_stored_search_is_consistent_with_its_rule(direction):
    """The smallest scanned scale reaching the target was taken: every smaller one fell short.

    Re-derived at the largest evaluated scale below the stored one (a full MR optimisation):
    its improvement is the stored one and falls short of the target.
    """
    s = load_parameter_set(CALIBRATED_SETS[direction])
    cal = s.calibration
    target, tol = cal["target_improvement_percent"], cal["search_tolerance_points"]
    assert abs(cal["achieved_improvement_percent"] - target) <= tol
    below = [(scale, value) for scale, value in zip(cal["evaluated_scales"], cal["evaluated_improvements_percent"])
             if scale < s.force_scale]
    assert below and all(value < target for _, value in below)
    assert cal["optimisations"] == len(cal["evaluated_scales"])
    scale, value = max(below)
    again, _, _ = mr_improvement(load_study(), default_record(), direction, scale, seed=cal["optimiser_seed"])
    assert again == pytest.approx(value, abs=1e-6), STALE
    assert again < target


@pytest.mark.xdist_group("reproduction")
@pytest.mark.parametrize("direction", ["x", "y"])
def test_stored_force_scale_gives_the_stored_improvement(direction, reproduction):
    """The reproduction (the calibrated set: the parent's shape at the stored force-size factor)
    improves on passive by the stored figure, within the calibration's tolerance of the paper's."""
    study = load_study()
    s = load_parameter_set(CALIBRATED_SETS[direction])
    cal = s.calibration
    cases = {(c["suspension"], c["direction"]): c for c in reproduction[0]["cases"]}
    mr, passive = cases["mr", direction], cases["passive", direction]
    assert mr["parameter_set"] == CALIBRATED_SETS[direction] and mr["optimiser_seed"] == cal["optimiser_seed"]
    value = mr["improvement_percent"]
    assert value == pytest.approx(cal["achieved_improvement_percent"], abs=1e-6), STALE
    assert value == pytest.approx(study.paper["mr"][direction]["improvement_percent"], abs=cal["tolerance_points"])
    assert mr["parameters"]["k"] == pytest.approx(cal["mr_optimum_k"], rel=1e-6), STALE
    assert passive["weighted_rms_acceleration_m_s2"] == pytest.approx(cal["passive_weighted_rms_acceleration_m_s2"],
                                                                      rel=1e-6), STALE
