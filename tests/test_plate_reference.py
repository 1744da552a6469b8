"""The plate on the element scheme (linearised in the yaw) against the SciPy reference (adaptive
solver, exact rotation, laws evaluated continuously)."""

import dataclasses

import numpy as np
import pytest

from platform_suspension.errors import InputError, SimulationError
from platform_suspension.excitation import from_arrays
from platform_suspension.simulation.plate import simulate_plate
from platform_suspension.simulation.reference_plate import simulate_plate_reference
from platform_suspension.models import MRBoucWen, MRLuGre, Passive, Skyhook
from platform_suspension.models.plate import Attachment, PlateSuspension, default_plate_geometry

FS = 400.0


@pytest.fixture(scope="module")
def record():
    """Random band-limited (1.5-15 Hz) cabin acceleration, 8 s, independent in x and y."""
    rng = np.random.default_rng(7)
    n = int(8 * FS)
    f = np.fft.rfftfreq(n, 1 / FS)

    def band():
        spectrum = rng.standard_normal(f.size) + 1j * rng.standard_normal(f.size)
        spectrum[(f < 1.5) | (f > 15.0)] = 0.0
        a = np.fft.irfft(spectrum, n)
        return a / a.std()

    return from_arrays(FS, x=band(), y=0.8 * band())


def centre_dampers():
    """The default plate (offset centre of mass, corner springs) with one damper per direction at
    the plate centre. Where two dampers act on one axis, or one acts with a long lever, their
    continuously evaluated on-off laws slide (switch infinitely often), which an adaptive solver
    cannot follow; the compiled scheme's sub-step laws can."""
    g = default_plate_geometry()
    return dataclasses.replace(g, dampers=(Attachment("x", (0.0, 0.0)), Attachment("y", (0.0, 0.0))))


CASES = {
    "passive": (Passive(4119.7, 1108.8), Passive(3691.4, 1169.1), default_plate_geometry, 2.0),
    "skyhook": (Skyhook(4119.7, 1500.0), Skyhook(3691.4, 3000.0), centre_dampers, 1.5),
    "mr": (MRBoucWen(3005.4, 1.08), MRLuGre(3010.7, 3.02), centre_dampers, 1.5),
    # Command dynamics: a first-order lag of the command (Spencer's 1/190 s; 5 ms) on each damper.
    "mr-lag": (MRBoucWen(3005.4, 1.08, command_lag=1.0 / 190.0), MRLuGre(3010.7, 3.02, command_lag=0.005),
               centre_dampers, 1.5),
}


@pytest.mark.parametrize("kind", list(CASES))
def test_compiled_matches_reference_on_the_metrics(record, kind):
    """Every metric within 5e-4 (the requirement is 0.5 %). Measured: at most 4.1e-4 (skyhook's
    a_w in y; passive 1.3e-4, MR 3.4e-4, MR with lags 1.4e-4): the yaw linearisation (of order
    theta^2, theta here up to 2.4 mrad RMS) plus the schemes' difference (the floor's
    acceleration as a first-order hold and fixed RK4 sub-steps with located switches, against
    the Hermite interpolant of its displacement and velocity and an adaptive solver)."""
    ux, uy, geometry, duration = CASES[kind]
    plate = PlateSuspension(ux, uy, geometry())
    compiled = simulate_plate(plate, record, duration, start=2.0)
    reference = simulate_plate_reference(plate, record, duration, start=2.0)
    m, mr = compiled.metrics().to_dict(), reference.metrics().to_dict()
    for name, value in m.items():
        if name != "weighting":
            assert value == pytest.approx(mr[name], rel=5e-4), name
    assert m["rotation_rms_rad"] > 1e-5  # the offset centre of mass turns the plate
    scale = np.abs(reference.seat_relative_displacement).max()
    assert np.abs(compiled.seat_relative_displacement - reference.seat_relative_displacement).max() < 5e-3 * scale
    # The reference solves the statics on its own equations (scipy root), not the scheme's.
    np.testing.assert_allclose(compiled.static_equilibrium, reference.static_equilibrium, rtol=1e-9, atol=1e-15)


def test_reference_stops_when_a_law_slides(record):
    plate = PlateSuspension(Skyhook(4119.7, 1500.0), Skyhook(3691.4, 3000.0))
    with pytest.raises(SimulationError, match="stalled"):
        simulate_plate_reference(plate, record, 1.0, start=2.0, max_evaluations_per_sample=2)


def test_reference_refuses_a_pure_delay(record):
    plate = PlateSuspension(MRBoucWen(3000.0, 1.0, delay=0.01), Passive(3000.0, 1000.0))
    with pytest.raises(InputError, match="delay"):
        simulate_plate_reference(plate, record, 1.0)


def test_preloaded_plate_equilibrium_is_found_independently(record):
    # The Bouc-Wen accumulator preload k1 x0 shifts the plate: the reference's own root finder
    # (exact rotation) and the scheme's Newton (linearised) agree on a non-trivial equilibrium, a
    # translation (the preload's line of action passes through the centre of mass's x: no yaw).
    plate = PlateSuspension(MRBoucWen(3005.4, 1.08, force_scale=1.0), Passive(3691.4, 1169.1))
    compiled = simulate_plate(plate, record, 0.05, start=2.0)
    reference = simulate_plate_reference(plate, record, 0.05, start=2.0)
    assert abs(compiled.static_equilibrium[0]) > 1e-5
    np.testing.assert_allclose(compiled.static_equilibrium, reference.static_equilibrium, rtol=1e-9, atol=1e-15)


def test_the_plate_file_against_the_exact_rotation_on_the_study_window():
    """The packaged plate.toml (the default geometry at Table 1's passive optimum, linearised in
    the yaw) and simulate_plate of that design against the reference over the first 5 s of the
    study's window (embedded record, from 10 s), within 1.5e-4. Measured: a_w -0.83e-4 (x) and
    -0.90e-4 (y; simulate_plate, in the plate's axes: -0.93e-4, -0.65e-4), RMS travel -0.98e-4,
    -0.74e-4, yaw RMS -0.58e-4 (over the whole 20 s window: a_w -1.00e-4, -0.80e-4). It is the
    schemes' difference: over 20 s the centred plate, which does not yaw, differs by as much
    (a_w -1.01e-4, -0.95e-4); the linearisation's own share is of order theta^2 ~ 2e-7 at the
    yaw RMS of 0.47 mrad."""
    from platform_suspension.platforms.files import load_platform
    from platform_suspension.simulation.structure_run import simulate_structure
    from platform_suspension.study.driver import default_record

    cabin = default_record()
    plate = PlateSuspension(Passive(4119.7, 1108.8), Passive(3691.4, 1169.1))
    reference = simulate_plate_reference(plate, cabin, 5.0, start=10.0).metrics()
    ours = simulate_plate(plate, cabin, 5.0, start=10.0).metrics()
    run = simulate_structure(load_platform("plate"), cabin, 5.0, start_s=10.0)
    m = run.metrics()
    for axis in "xy":
        a_w, travel = (getattr(reference, f"{name}_{axis}") for name in ("weighted_rms_acceleration",
                                                                         "rms_relative_displacement"))
        assert m.outputs[f"seat_{axis}"].weighted_rms_acceleration_m_s2 == pytest.approx(a_w, rel=1.5e-4)
        assert m.outputs[f"seat_{axis}"].rms_travel_m == pytest.approx(travel, rel=1.5e-4)
        assert getattr(ours, f"weighted_rms_acceleration_{axis}") == pytest.approx(a_w, rel=1.5e-4)
        assert getattr(ours, f"rms_relative_displacement_{axis}") == pytest.approx(travel, rel=1.5e-4)
    theta = run.relative_coordinates[2]
    assert np.sqrt(np.mean(theta ** 2)) == pytest.approx(reference.rotation_rms, rel=1.5e-4)
    assert ours.rotation_rms == pytest.approx(reference.rotation_rms, rel=1.5e-4)
