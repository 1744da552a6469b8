"""Geometry, mass properties and the small-angle linear model of the 3-DOF plate."""

import numpy as np
import pytest
from scipy.linalg import eigh

from platform_suspension.errors import InputError
from platform_suspension.models.plate import (
    Attachment,
    Body,
    PlateGeometry,
    default_plate_geometry,
    load_plate_geometry,
    plate_damping_matrix,
    plate_mass_matrix,
    plate_modes,
    plate_stiffness_matrix,
    rigid_body_properties,
)

CORNERS = [(0.4, 0.35), (0.4, -0.35), (-0.4, 0.35), (-0.4, -0.35)]


def corner_springs():
    return tuple(Attachment(a, p) for a in "xy" for p in CORNERS)


def mid_dampers():
    return (Attachment("x", (0, 0.35)), Attachment("x", (0, -0.35)),
            Attachment("y", (0.4, 0)), Attachment("y", (-0.4, 0)))


def test_parallel_axis_theorem_for_two_point_masses():
    # Two 1 kg points 1 m apart: centre of mass midway, J = 2 * 1 * 0.5^2 = 0.5 kg m^2.
    props = rigid_body_properties([Body("a", 1.0, 0.0, (0.0, 0.0)), Body("b", 1.0, 0.0, (1.0, 0.0))])
    assert props.mass == 2.0
    assert props.com == (0.5, 0.0)
    assert props.yaw_inertia == pytest.approx(0.5)


def test_default_geometry_mass_properties():
    g = default_plate_geometry()
    assert g.mass == pytest.approx(170.0)  # as the two-unit upper part (SPEC 2)
    # Operator 80 kg at (0.10, -0.05): centre of mass 80/170 of that offset.
    assert g.com == pytest.approx((0.10 * 80 / 170, -0.05 * 80 / 170))
    own = 3.77 + 3.0 + 3.4
    parallel = 90 * np.hypot(*g.com) ** 2 + 80 * np.hypot(0.10 - g.com[0], -0.05 - g.com[1]) ** 2
    assert g.yaw_inertia == pytest.approx(own + parallel)
    assert g.count("springs", "x") == g.count("springs", "y") == 4
    assert g.count("dampers", "x") == g.count("dampers", "y") == 2


def test_centred_plate_decouples_into_translations_and_yaw():
    g = default_plate_geometry().centred()
    k_x, k_y = 4000.0, 3500.0
    f = plate_modes(g, k_x, k_y).frequencies_hz
    # Corners at (+-a, +-b): K_tt = 4 k_x b^2 + 4 k_y a^2.
    k_tt = 4 * k_x * 0.35**2 + 4 * k_y * 0.40**2
    expected = np.sort([np.sqrt(4 * k_x / g.mass), np.sqrt(4 * k_y / g.mass),
                        np.sqrt(k_tt / g.yaw_inertia)]) / (2 * np.pi)
    assert f == pytest.approx(expected, rel=1e-12)


def test_offset_stiffness_matrix_matches_hand_derivation():
    g = default_plate_geometry()
    ex, ey = g.com
    k_x, k_y = 4100.0, 3700.0
    # Hand-derived: x springs give K_xt = -sum k (y_i - ey), y springs K_yt = sum k (x_i - ex).
    k_xt = -sum(k_x * (y - ey) for _, y in CORNERS)
    k_yt = sum(k_y * (x - ex) for x, _ in CORNERS)
    k_tt = sum(k_x * (y - ey) ** 2 for _, y in CORNERS) + sum(k_y * (x - ex) ** 2 for x, _ in CORNERS)
    expected = np.array([[4 * k_x, 0, k_xt], [0, 4 * k_y, k_yt], [k_xt, k_yt, k_tt]])
    assert plate_stiffness_matrix(g, k_x, k_y) == pytest.approx(expected, rel=1e-12)
    w2 = eigh(expected, np.diag([g.mass, g.mass, g.yaw_inertia]), eigvals_only=True)
    assert plate_modes(g, k_x, k_y).frequencies_hz == pytest.approx(np.sqrt(w2) / (2 * np.pi), rel=1e-12)
    # Damping: two dampers per direction, each half the unit's coefficient.
    c = plate_damping_matrix(g, 1000.0, 1200.0)
    assert c[0, 0] == pytest.approx(1000.0) and c[1, 1] == pytest.approx(1200.0)
    assert c[0, 2] == pytest.approx(-500.0 * ((0.35 - ey) + (-0.35 - ey)))
    assert plate_mass_matrix(g) == pytest.approx(np.diag([g.mass, g.mass, g.yaw_inertia]))


def test_offset_couples_the_modes():
    g = default_plate_geometry()
    k_x, k_y = 4119.7, 3691.4
    modes = plate_modes(g, k_x, k_y)
    # Both translational modes carry rotation, and the offset pushes the frequencies apart
    # from the uncoupled ones (the lower mode down, the yaw mode up).
    assert np.all(np.abs(modes.shapes[2, :2]) > 0.05 * np.abs(modes.shapes[:2, :2]).max())
    f_uncoupled = np.sqrt(np.array([4 * k_y, 4 * k_x]) / g.mass) / (2 * np.pi)
    assert modes.frequencies_hz[0] < f_uncoupled[0]
    assert modes.frequencies_hz[2] > plate_modes(g.centred(), k_x, k_y).frequencies_hz[2]


@pytest.mark.parametrize("springs, match", [
    # all springs at one point: rotation about it is free
    (tuple(Attachment(a, (0.1, 0.2)) for a in "xxyy"), "rotation"),
    # x springs on the line y = 0, y springs on the line x = 0: every line of action through the origin
    ((Attachment("x", (0.3, 0)), Attachment("x", (-0.3, 0)), Attachment("y", (0, 0.3)), Attachment("y", (0, -0.3))),
     "rotation"),
    ((Attachment("x", (0.3, 0.3)), Attachment("x", (-0.3, -0.3))), "no spring acting along y"),
])
def test_unrestrained_spring_layouts_are_rejected(springs, match):
    with pytest.raises(InputError, match=match):
        PlateGeometry(170.0, 10.0, (0.0, 0.0), springs, mid_dampers())


@pytest.mark.parametrize("mass, inertia, match", [
    (-170.0, 10.0, "mass must be positive"),
    (0.0, 10.0, "mass must be positive"),
    (170.0, 0.0, "yaw inertia must be positive"),
    (170.0, -1.0, "yaw inertia must be positive"),
    (170.0, float("nan"), "yaw inertia must be positive"),
])
def test_bad_mass_properties_are_rejected(mass, inertia, match):
    with pytest.raises(InputError, match=match):
        PlateGeometry(mass, inertia, (0.0, 0.0), corner_springs(), mid_dampers())


def test_bad_bodies_and_units_are_rejected():
    with pytest.raises(InputError, match="mass must be positive"):
        Body("operator", -80.0, 3.4, (0, 0))
    with pytest.raises(InputError, match="yaw inertia must be >= 0"):
        Body("operator", 80.0, -3.4, (0, 0))
    with pytest.raises(InputError, match="axis must be 'x' or 'y'"):
        Attachment("z", (0, 0))
    with pytest.raises(InputError, match="pair of coordinates"):
        Attachment("x", (0, 0, 1))
    with pytest.raises(InputError, match="no damper acting along y"):
        PlateGeometry(170.0, 10.0, (0, 0), corner_springs(), mid_dampers()[:2])


def test_geometry_file_errors(tmp_path):
    with pytest.raises(InputError, match="not found"):
        load_plate_geometry(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("name = 'x'\n[[body]]\nname='p'\nmass=1\nyaw_inertia=1\nposition=[0,0]\n")
    with pytest.raises(InputError, match="lacks 'spring'"):
        load_plate_geometry(bad)
