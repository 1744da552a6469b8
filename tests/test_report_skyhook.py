"""The skyhook force surface of the report is the model's law (Eq. 3-7), point by point."""

import numpy as np

from platform_suspension.report.figures import skyhook_force_surface


def test_surface_is_c_sky_times_velocity_where_the_law_is_on():
    v = np.linspace(-0.05, 0.05, 21)
    r = np.linspace(-0.04, 0.04, 17)
    V, R = np.meshgrid(v, r, indexing="ij")
    F = skyhook_force_surface(V, R, 1500.0)
    expected = np.where(V * R > 0.0, 1500.0 * V, 0.0)  # Eq. 5-7, written out
    np.testing.assert_array_equal(F, expected)
    # A semi-active damper never supplies power: F (x' - u') >= 0 everywhere.
    assert np.all(F * R >= 0.0)
