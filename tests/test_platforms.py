"""Platforms as objects: a plain mapping, what each knows, and the two-unit problem against the engine."""

import numpy as np
import pytest

from platform_suspension.errors import InputError
from platform_suspension.study.platforms import PLATFORMS, PlatePlatform, TwoUnitPlatform


def test_platforms_are_a_plain_mapping_of_classes():
    assert PLATFORMS == {"two-unit": TwoUnitPlatform, "plate-3dof": PlatePlatform}
    assert TwoUnitPlatform.directions == PlatePlatform.directions == ("x", "y")
    with pytest.raises(InputError, match="takes none"):
        TwoUnitPlatform.from_options({"geometry": "x"})


def test_two_unit_units_templates_and_problem(two_unit_study, default_record):
    from platform_suspension.models import MRLuGre
    from platform_suspension.simulation import simulate_batch

    platform = two_unit_study.platform
    units = platform.units(two_unit_study)
    assert [u.label for u in units] == ["passive x", "passive y", "skyhook x", "skyhook y", "mr x", "mr y"]
    mr_y = platform.template(two_unit_study, units[-1])
    assert isinstance(mr_y, MRLuGre) and mr_y.k == 4500.0 and mr_y.command == 2.0
    problem = platform.problem(two_unit_study, units[1], default_record)
    assert problem.names == ("k", "c") and [v.unit for v in problem.variables] == ["N/m", "N s/m"]
    X = np.array([[3500.0, 900.0], [5000.0, 1500.0]])
    F = problem.evaluate(X)
    m = simulate_batch(platform.template(two_unit_study, units[1]), {"k": X[:, 0], "c": X[:, 1]}, 170.0,
                       default_record.axis("y"), 20.0, start=10.0)
    np.testing.assert_array_equal(F[:, 0], m.weighted_rms_acceleration)
    np.testing.assert_array_equal(F[:, 1], m.rms_relative_displacement)


def test_a_record_too_short_for_the_window_is_refused(two_unit_study):
    from platform_suspension.excitation import excavator_cabin

    unit = two_unit_study.platform.units(two_unit_study)[0]
    with pytest.raises(InputError, match="too short"):
        two_unit_study.platform.problem(two_unit_study, unit, excavator_cabin(duration_s=15.0))


def test_the_platform_files_package_points_to_a_studys_platforms():
    import platform_suspension.platforms as files

    assert callable(files.load_platform)
    with pytest.raises(AttributeError, match="platform_suspension.study.platforms"):
        files.PLATFORMS
