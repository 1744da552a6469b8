"""The 3-DOF plate simulation: equivalence with the 1-DOF units, modes, energy, batch, errors."""

import numpy as np
import pytest
from scipy.linalg import eigh

from platform_suspension.errors import InputError
from platform_suspension.excitation import AxisMotion, from_arrays
from platform_suspension.simulation.plate import plate_substeps, simulate_plate, simulate_plate_batch
from platform_suspension.simulation.structure import Element, Output, Structure
from platform_suspension.simulation.structure_run import simulate_structure
from platform_suspension.models import MRBoucWen, MRLuGre, Passive, Skyhook
from platform_suspension.models.plate import PlateSuspension, default_plate_geometry

FS = 400.0


@pytest.fixture(scope="module")
def record():
    """10 s of a digging-like excitation: 2.418 Hz line plus broadband noise, x and y."""
    rng = np.random.default_rng(2631)
    t = np.arange(int(10 * FS)) / FS
    ax = 0.5 * np.sin(2 * np.pi * 2.418 * t) + 0.3 * rng.standard_normal(t.size)
    ay = 0.6 * np.sin(2 * np.pi * 2.418 * t + 1.0) + 0.3 * rng.standard_normal(t.size)
    return from_arrays(FS, x=ax, y=ay)


def mr_units():
    # A Bouc-Wen damper sized for the platform (force-size factor 0.05) and two LuGre dampers.
    return MRBoucWen(3005.4, 1.08, force_scale=0.05), MRLuGre(3010.7, 3.02)


UNIT_PAIRS = {
    "passive": (Passive(4119.7, 1108.8), Passive(3691.4, 1169.1)),
    "skyhook": (Skyhook(4119.7, 1500.0), Skyhook(3691.4, 1400.0)),
    "mr": mr_units(),
    # Command dynamics: a 4 ms pure delay and a first-order lag (Spencer's 1/190 s in x).
    "mr-delay-lag": (MRBoucWen(3005.4, 1.08, force_scale=0.05, delay=0.004, command_lag=1.0 / 190.0),
                     MRLuGre(3010.7, 3.02, delay=0.004, command_lag=0.005)),
}


def unit_structure(unit, mass, axis):
    """The 1-DOF unit of a design (SPEC 2: four springs of k, its damper or dampers) on one axis,
    written out here as a platform of the element scheme."""
    row = {"platform": 1.0, axis: -1.0}
    if isinstance(unit, Passive):
        values, count = {"model": "passive", "c": unit.c}, 1
    elif isinstance(unit, Skyhook):
        values, count = {"model": "skyhook", "c_sky": unit.c_sky}, 1
    else:
        values = {"model": "mr-bouc-wen" if isinstance(unit, MRBoucWen) else "mr-lugre", "command": unit.command,
                  "parameter_set": unit.parameter_set, "force_scale": unit.scale, "delay": unit.delay}
        if unit.command_lag is not None:
            values["command_lag"] = unit.command_lag
        count = unit.n_dampers
    return Structure("unit", ("platform",), [[mass]], (axis,), (
        Element("springs", "spring", row, {"k": unit.k}, 4), Element("damper", "damper", row, values, count)),
        (Output("platform", {"platform": 1.0}, axis),))


def unit_damper_force(run, structure):
    """The unit's damper force [N] (all its dampers): the scheme's, or a viscous damper's c d'."""
    if "damper" in run.scheme_elements:
        return run.force("damper")
    return structure.element("damper").values["c"] * run.relative_velocities[0]


@pytest.mark.parametrize("kind", sorted(UNIT_PAIRS))
def test_centred_plate_equals_two_independent_units(record, kind):
    """Centred mass + symmetric layout: each direction is the 1-DOF unit, and no rotation.

    The unit is written out as its own platform of the same scheme. Passive: to rounding.
    Switching laws: the plate's sub-steps are also split where the other direction's dampers
    switch, so the two agree within a fraction of the integration error (the unit at 8 times
    the sub-steps; measured: skyhook 2e-7 of it, MR with delay and lag 0.006, MR 0.11 in y,
    the LuGre dampers' sub-steps split where the Bouc-Wen damper switches), not bit for bit.
    """
    ux, uy = UNIT_PAIRS[kind]
    g = default_plate_geometry().centred()
    plate = PlateSuspension(ux, uy, g)
    s = plate_substeps(plate, FS)
    res = simulate_plate(plate, record, substeps=s)
    m = res.metrics()
    assert np.all(res.rotation == 0.0)
    for i, (unit, axis) in enumerate(((ux, "x"), (uy, "y"))):
        structure = unit_structure(unit, g.mass, axis)
        ref = simulate_structure(structure, record, substeps=s)
        travel = ref.output_travel[0]
        scale = np.max(np.abs(travel))
        difference = np.max(np.abs(res.seat_relative_displacement[i] - travel)) / scale
        a_w = (m.weighted_rms_acceleration_x, m.weighted_rms_acceleration_y)[i]
        if kind == "passive":
            assert difference < 1e-12
            np.testing.assert_allclose(res.seat_acceleration[i], ref.output_acceleration[0], rtol=0,
                                       atol=1e-12 * np.max(np.abs(ref.output_acceleration[0])))
        else:
            fine = simulate_structure(structure, record, substeps=8 * s)
            error = np.max(np.abs(fine.output_travel[0] - travel)) / scale
            assert difference < 0.2 * error
        assert a_w == pytest.approx(ref.metrics().outputs["platform"].weighted_rms_acceleration_m_s2, rel=1e-5)
        dampers = [j for j, u in enumerate(g.dampers) if u.axis == axis]
        force = unit_damper_force(ref, structure)
        np.testing.assert_allclose(res.damper_force[dampers].sum(axis=0), force, rtol=0,
                                   atol=2e-3 * np.max(np.abs(force)))


def pulse_motion(name, amplitude, duration_s, fs, t_pulse=0.25):
    """A smooth displacement pulse A sin^2(pi t / T) of the cabin floor, then rest."""
    t = np.arange(int(duration_s * fs)) / fs
    on = t < t_pulse
    u = np.where(on, amplitude * np.sin(np.pi * t / t_pulse) ** 2, 0.0)
    v = np.where(on, amplitude * np.pi / t_pulse * np.sin(2 * np.pi * t / t_pulse), 0.0)
    a = np.where(on, amplitude * 2 * (np.pi / t_pulse) ** 2 * np.cos(2 * np.pi * t / t_pulse), 0.0)
    return AxisMotion(name, fs, a, v, u, a, 0.0)


def spectral_peaks(signals, fs, n_peaks):
    """Frequencies of the n largest peaks of the summed normalised Hann spectra (parabolic refinement)."""
    n = signals[0].size
    w = np.hanning(n)
    total = sum(np.abs(np.fft.rfft(w * (s - s.mean()))) ** 2 for s in signals)
    total = total / total.max()
    f = np.fft.rfftfreq(n, 1 / fs)
    i = np.flatnonzero((total[1:-1] > total[:-2]) & (total[1:-1] > total[2:]) & (total[1:-1] > 1e-4)) + 1
    i = i[np.argsort(total[i])[::-1][:n_peaks]]
    peaks = []
    for k in i:
        a, b, c = np.log(total[k - 1:k + 2])
        peaks.append(f[k] + 0.5 * (a - c) / (a - 2 * b + c) * (f[1] - f[0]))
    return np.sort(peaks)


def test_offset_free_vibration_matches_linear_eigenvalues():
    """Offset mass: rotation couples x and y; the free vibration rings at the eigenfrequencies
    of the 3x3 mass-stiffness system written out by hand for the corner springs."""
    g = default_plate_geometry()
    k_x, k_y = 4119.7, 3691.4
    plate = PlateSuspension(Passive(k_x, 0.0), Passive(k_y, 0.0), g)
    fs, duration = 200.0, 120.0
    base = (pulse_motion("x", 2e-3, duration, fs), pulse_motion("y", 1e-3, duration, fs))
    res = simulate_plate(plate, base)
    ring = res.time > 0.5
    # Coupling: a pulse without moment about the plate centre turns the offset plate.
    assert np.max(np.abs(res.rotation)) > 1e-4
    assert np.max(np.abs(res.rotation)) < 1e-2  # small amplitude: the yaw linearisation holds
    # Independent truth: M and K written out for the corner springs, eigenvalues by eigh.
    ex, ey = g.com
    a, b = 0.40, 0.35
    corners = [(a, b), (a, -b), (-a, b), (-a, -b)]
    k_xt = -sum(k_x * (y - ey) for _, y in corners)
    k_yt = sum(k_y * (x - ex) for x, _ in corners)
    k_tt = sum(k_x * (y - ey) ** 2 + k_y * (x - ex) ** 2 for x, y in corners)
    K = np.array([[4 * k_x, 0.0, k_xt], [0.0, 4 * k_y, k_yt], [k_xt, k_yt, k_tt]])
    M = np.diag([g.mass, g.mass, g.yaw_inertia])
    f_linear = np.sqrt(eigh(K, M, eigvals_only=True)) / (2 * np.pi)
    signals = [res.com_displacement[0][ring], res.com_displacement[1][ring], 0.3 * res.rotation[ring]]
    f_measured = spectral_peaks(signals, fs, 3)
    np.testing.assert_allclose(f_measured, f_linear, rtol=1e-3)
    np.testing.assert_allclose(plate.modes().frequencies_hz, f_linear, rtol=1e-12)


def test_offset_rotation_couples_x_into_y(record):
    """With an offset, excitation in x alone moves the seat in y (through the yaw); centred, it does not."""
    n = record.n_samples
    x_only = from_arrays(FS, x=record.accelerations["x"], y=np.zeros(n))
    units = UNIT_PAIRS["passive"]
    offset = simulate_plate(PlateSuspension(*units), x_only)
    centred = simulate_plate(PlateSuspension(*units, default_plate_geometry().centred()), x_only)
    assert np.max(np.abs(centred.seat_relative_displacement[1])) == 0.0
    assert np.max(np.abs(centred.rotation)) == 0.0
    m = offset.metrics()
    assert m.rotation_rms > 1e-5
    assert m.rms_relative_displacement_y > 1e-3 * m.rms_relative_displacement_x


def test_local_skyhook_never_supplies_power(record):
    res = simulate_plate(PlateSuspension(*UNIT_PAIRS["skyhook"]), record)
    power = res.damper_power()
    assert np.all(power >= 0.0)
    on = res.damper_command > 0
    assert np.all(on.any(axis=1) & ~on.all(axis=1))  # every damper switches, by its own point's motion
    # The law is local: the dampers of one direction do not switch together.
    x_dampers = [i for i, u in enumerate(res.suspension.geometry.dampers) if u.axis == "x"]
    assert np.any(on[x_dampers[0]] != on[x_dampers[1]])


def test_mr_dampers_dissipate_over_each_cycle():
    """Harmonic cabin motion: over whole cycles every MR damper absorbs energy (positive work)."""
    f0, fs, duration = 2.418, FS, 8 * 1 / 2.418 * 6
    t = np.arange(int(round(duration * fs))) / fs
    ax = 1.0 * np.sin(2 * np.pi * f0 * t)
    ay = 0.8 * np.sin(2 * np.pi * f0 * t + 0.7)
    rec = from_arrays(fs, x=ax, y=ay, highpass_hz=0.0)
    res = simulate_plate(PlateSuspension(*mr_units()), rec)
    period = int(round(fs / f0 * 5))  # 5 cycles: an integer number of samples to 0.1 %
    power = res.damper_power()
    for c in range(1, 4):  # after the first start-up window
        window = slice(c * period, (c + 1) * period)
        work = power[:, window].sum(axis=1) / fs
        assert np.all(work > 0.0), work


def _batch_and_single_runs(record, kind, geometry):
    plate = PlateSuspension(*UNIT_PAIRS[kind], geometry)
    level = plate.x.design_variables[1]
    designs = {"k_x": [3005.4, 3500.0], f"{level}_x": [1.08, 0.5] if kind == "mr" else [1500.0, 600.0],
               "k_y": [3010.7, 4000.0], f"{level}_y": [3.02, 1.0] if kind == "mr" else [1400.0, 3000.0]}
    batch = simulate_plate_batch(plate, designs, record)
    singles = [simulate_plate(plate.replace(**{k: v[j] for k, v in designs.items()}), record).metrics()
               for j in range(2)]
    return batch, singles


@pytest.mark.parametrize("kind", ["mr", "skyhook"])
def test_a_batch_of_switching_designs_is_their_single_runs(record, kind):
    """The scheme's parallel batch integrates each design as its single run. On the centred
    plate (no yaw) the metrics agree to rounding (the weighting and the travel's sum of squares
    reduce arrays of other shapes)."""
    batch, singles = _batch_and_single_runs(record, kind, default_plate_geometry().centred())
    for j, single in enumerate(singles):
        for name in ("weighted_rms_acceleration_x", "weighted_rms_acceleration_y", "rms_relative_displacement_x",
                     "rms_relative_displacement_y"):
            assert getattr(batch, name)[j] == pytest.approx(getattr(single, name), rel=1e-13)
        assert batch.rotation_rms[j] == single.rotation_rms == 0.0  # the centred plate does not yaw
    assert batch.total_value[0] == pytest.approx(np.hypot(batch.weighted_rms_acceleration_x[0],
                                                          batch.weighted_rms_acceleration_y[0]))


@pytest.mark.parametrize("kind", ["mr", "skyhook", "passive"])
def test_a_batch_weights_the_seat_acceleration_in_the_cabin_s_axes(record, kind):
    """On the offset plate the single run resolves the seat acceleration in the plate's axes,
    turned by the yaw; a batch (no histories) weights the structure's cabin-axis outputs. At a
    yaw RMS of 0.2-1 mrad the two a_w differ by at most 3e-5 (measured; 1e-4 held); the travel
    and the yaw are the same quantities (passive: the exact discretisation against RK4, within
    1e-8)."""
    batch, singles = _batch_and_single_runs(record, kind, default_plate_geometry())
    for j, single in enumerate(singles):
        assert 1e-4 < single.rotation_rms < 2e-3
        for name in ("weighted_rms_acceleration_x", "weighted_rms_acceleration_y"):
            assert getattr(batch, name)[j] == pytest.approx(getattr(single, name), rel=1e-4)
        for name in ("rms_relative_displacement_x", "rms_relative_displacement_y", "rotation_rms"):
            assert getattr(batch, name)[j] == pytest.approx(getattr(single, name), rel=1e-8)


def test_a_batch_of_passive_designs_runs_exactly_discretised(record):
    """Passive designs are linear: the batch runs them by the exact discretisation (first-order
    hold, recursive weighting); on the centred plate (no yaw) within the RK4 scheme's and the
    recursive weighting's error of their single runs (the unit file's bounds: travel 2e-5,
    a_w 1e-4)."""
    plate = PlateSuspension(*UNIT_PAIRS["passive"], default_plate_geometry().centred())
    designs = {"k_x": [3000.0, 4119.7, 6000.0], "c_x": [200.0, 1108.8, 2500.0],
               "k_y": [6000.0, 3691.4, 3000.0], "c_y": [2500.0, 1169.1, 200.0]}
    batch = simulate_plate_batch(plate, designs, record)
    for j in range(3):
        single = simulate_plate(plate.replace(**{k: v[j] for k, v in designs.items()}), record).metrics()
        for axis in "xy":
            assert getattr(batch, f"rms_relative_displacement_{axis}")[j] == pytest.approx(
                getattr(single, f"rms_relative_displacement_{axis}"), rel=2e-5)
            assert getattr(batch, f"weighted_rms_acceleration_{axis}")[j] == pytest.approx(
                getattr(single, f"weighted_rms_acceleration_{axis}"), rel=1e-4)


def test_static_equilibrium_of_the_preloaded_plate():
    """Bouc-Wen accumulators k1 x0 push the plate along x: at rest it sits where springs balance them."""
    rest = from_arrays(FS, x=np.zeros(800), y=np.zeros(800))
    bw = MRBoucWen(3000.0, 1.0, force_scale=0.05)
    plate = PlateSuspension(bw, Passive(3000.0, 1000.0))
    res = simulate_plate(plate, rest)
    p = bw.damper_parameters()
    expected = p["k1"] * p["x0"] / (4 * 3000.0 + p["k1"])
    assert res.static_equilibrium[0] == pytest.approx(expected, rel=1e-12)
    assert np.max(np.abs(res.seat_relative_displacement)) < 1e-15
    assert np.max(np.abs(res.rotation)) < 1e-15


def test_bad_inputs_are_rejected(record):
    plate = PlateSuspension(*UNIT_PAIRS["passive"])
    with pytest.raises(InputError, match="no design variable 'c_sky_x'"):
        simulate_plate_batch(plate, {"c_sky_x": [1.0]}, record)
    with pytest.raises(InputError, match="k_y = -1 N/m must be > 0"):
        simulate_plate_batch(plate, {"k_y": [-1.0]}, record)
    with pytest.raises(InputError, match="record with x and y axes"):
        simulate_plate(plate, record.axis("x"))
    with pytest.raises(InputError, match="must be a Passive, Skyhook"):
        PlateSuspension("passive", Passive(1.0, 1.0))
    with pytest.raises(InputError, match="substeps"):
        simulate_plate(plate, record, substeps=0)
    with pytest.raises(InputError, match="weighted Wd"):
        simulate_plate_batch(plate, {"k_x": [3000.0]}, record, weighting="Wk")
