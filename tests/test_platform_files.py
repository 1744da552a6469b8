"""A platform is data: platform files, the one scheme that reads them, the linear fast path.

Each number is held to something independent: a linear system's transfer function, a fine-step
SciPy solution with the end stops; the packaged unit and plate files to the structures the
paper's platforms are written as.
"""

import copy
import math
import tomllib

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from platform_suspension.errors import InputError
from platform_suspension.excitation import from_arrays
from platform_suspension.models import MRBoucWen, MRLuGre, Passive, Skyhook
from platform_suspension.platforms.files import load_platform, packaged_platforms, parse_platform, platform_path
from platform_suspension.simulation import simulate
from platform_suspension.simulation.structure_run import simulate_structure, simulate_structure_batch
from platform_suspension.study.driver import default_record

K_UNIT, C_UNIT, MASS_UNIT = 4119.7, 1108.8, 220.0


@pytest.fixture(scope="module")
def record():
    return default_record()


def _unit_doc():
    with platform_path("unit").open("rb") as f:
        return tomllib.load(f)


def test_packaged_platforms_load():
    assert {"unit", "seat"} <= set(packaged_platforms())
    unit = load_platform("unit")
    # sqrt(4 k / m) / 2 pi: the paper's 1.38 Hz.
    assert unit.natural_frequencies()[0] == pytest.approx(math.sqrt(4 * K_UNIT / MASS_UNIT) / (2 * math.pi), rel=1e-12)


@pytest.mark.parametrize("model, values, old", [
    ("passive", {"damper.c": C_UNIT}, lambda: Passive(K_UNIT, C_UNIT)),
    ("skyhook", {"damper.model": "skyhook", "damper.c_sky": 2500.0}, lambda: Skyhook(K_UNIT, 2500.0)),
    ("mr-bouc-wen", {"damper.model": "mr-bouc-wen", "damper.command": 1.0}, lambda: MRBoucWen(K_UNIT, 1.0)),
    ("mr-lugre", {"damper.model": "mr-lugre", "damper.command": 1.0}, lambda: MRLuGre(K_UNIT, 1.0, n_dampers=1)),
])
def test_unit_file_is_the_unit_of_simulate(record, model, values, old):
    """The packaged unit file is the unit that simulate() writes as a platform (engine.unit_structure):
    the same mass, stiffness and damping, the same damper element; so the two give the same numbers
    (simulate itself is held to the SciPy reference in tests/test_simulation_reference.py)."""
    from platform_suspension.simulation.engine import unit_structure

    unit = load_platform("unit").with_values(values)
    built = unit_structure(old(), MASS_UNIT)
    for matrix in ("mass_matrix", "stiffness_matrix", "damping_matrix"):
        a, b = getattr(built, matrix), getattr(unit, matrix)
        np.testing.assert_array_equal(a if isinstance(a, np.ndarray) else a(), b if isinstance(b, np.ndarray) else b())
    damper, file_damper = built.element("damper"), unit.element("damper")
    assert (damper.model, damper.count, dict(damper.row)) == (file_damper.model, file_damper.count, dict(file_damper.row))
    ref = simulate(old(), MASS_UNIT, record.axis("x"), 20.0, start=10.0).metrics()
    new = simulate_structure(unit, record, 20.0, start_s=10.0).metrics()
    out = new.outputs["platform"]
    assert out.weighted_rms_acceleration_m_s2 == pytest.approx(ref.weighted_rms_acceleration, rel=1e-12)
    assert out.rms_travel_m == pytest.approx(ref.rms_relative_displacement, rel=1e-12)
    assert out.peak_travel_m == pytest.approx(ref.peak_relative_displacement, rel=1e-12)
    assert new.elements["springs"].rms_relative_displacement_m == pytest.approx(out.rms_travel_m, rel=1e-12)


def test_damper_count_multiplies_its_force(record):
    """Two LuGre dampers of count 2 are the unit engine's default pair."""
    doc = _unit_doc()
    doc["elements"]["damper"] = {"kind": "damper", "model": "mr-lugre", "command": 1.0, "count": 2,
                                 "coordinate": doc["elements"]["damper"]["coordinate"]}
    ref = simulate(MRLuGre(K_UNIT, 1.0), MASS_UNIT, record.axis("x"), 10.0, start=10.0).metrics()
    new = simulate_structure(parse_platform(doc), record, 10.0, start_s=10.0).metrics().outputs["platform"]
    assert new.weighted_rms_acceleration_m_s2 == pytest.approx(ref.weighted_rms_acceleration, rel=5e-4)


def test_linear_batch_matches_the_scheme(record):
    """The exact discretisation (first-order hold, recursive weighting) agrees with RK4."""
    unit = load_platform("unit")
    ks, cs = np.array([2500.0, K_UNIT, 7000.0]), np.array([300.0, C_UNIT, 3500.0])
    batch = simulate_structure_batch(unit, {"springs.k": ks, "damper.c": cs}, record, 20.0, start_s=10.0)
    assert batch.linear
    for i, (k, c) in enumerate(zip(ks, cs)):
        one = simulate_structure(unit.with_values({"springs.k": k, "damper.c": c}), record, 20.0, start_s=10.0)
        m = one.metrics().outputs["platform"]
        assert batch.rms("platform")[i] == pytest.approx(m.rms_travel_m, rel=2e-5)
        # The recursive weighting against the single run's exact one: within 1e-4.
        assert batch.weighted_rms_acceleration[0, i] == pytest.approx(m.weighted_rms_acceleration_m_s2, rel=1e-4)
        assert batch.peak("platform")[i] == pytest.approx(m.peak_travel_m, rel=2e-4)


def test_seat_steady_state_matches_its_transfer_function():
    """A sinusoidal floor: the occupant's acceleration amplitude is |H(f)| of M, K, C written out
    here from the file's values (frame 20 kg, occupant 60 kg)."""
    M = np.diag([20.0, 60.0])
    K = np.array([[12000.0 + 60000.0, -60000.0], [-60000.0, 60000.0]])
    C = np.array([[800.0 + 1500.0, -1500.0], [-1500.0, 1500.0]])
    seat = load_platform("seat")
    # At 2000 samples/s the linear interpolation of the floor between samples and the outputs'
    # interval means change a 12 Hz amplitude by less than 2e-4.
    fs, amplitude = 2000.0, 0.5
    t = np.arange(int(30 * fs)) / fs
    for f in (1.0, 2.0, 5.0, 12.0):
        w = 2 * math.pi * f
        rec = from_arrays(fs, z=amplitude * np.sin(w * t), highpass_hz=0.0)
        run = simulate_structure(seat, rec, highpass_hz=0.0)
        r = np.linalg.solve(K + 1j * w * C - w * w * M, -M @ np.ones(2))
        expected = abs(1.0 - w * w * r[1])
        tail = slice(int(20 * fs), None)
        a, base = run.acceleration("seat")[tail], run.base_acceleration[0][tail]
        # RMS over whole periods of the tail: amplitude ratio.
        assert np.sqrt(np.mean(a * a) / np.mean(base * base)) == pytest.approx(expected, rel=5e-4)


def test_the_transmissibility_is_the_transfer_function_of_the_file():
    """The unit's against the study's Eq. 1-2 (study.spectral), the seat's against its M, K, C
    written out here; a platform with a non-linear element has none."""
    from platform_suspension.study.spectral import passive_unit_response

    f = np.geomspace(0.3, 40.0, 50)
    expected, _ = passive_unit_response(f, K_UNIT, C_UNIT, MASS_UNIT)
    np.testing.assert_allclose(load_platform("unit").transmissibility(f, "platform"), expected, rtol=1e-12)
    M = np.diag([20.0, 60.0])
    K = np.array([[12000.0 + 60000.0, -60000.0], [-60000.0, 60000.0]])
    C = np.array([[800.0 + 1500.0, -1500.0], [-1500.0, 1500.0]])
    seat = load_platform("seat")
    with pytest.raises(InputError, match="element end_stops is not linear"):
        seat.transmissibility(f, "seat")
    # The run of a seat whose end stops never touched followed its linear elements alone.
    assert seat.linear_part() is None
    linear = seat.linear_part(["end_stops"])
    assert [e.name for e in linear.elements] == [e.name for e in seat.elements if e.kind != "end-stop"]
    for fi, t in zip(f, linear.transmissibility(f, "seat")):
        w = 2 * math.pi * fi
        r = np.linalg.solve(K + 1j * w * C - w * w * M, -M @ np.ones(2))
        assert t == pytest.approx(1.0 - w * w * r[1], rel=1e-12)


def test_the_two_unit_file_is_the_two_units(record):
    """The packaged two-unit platform (the lower part in x carrying the upper part in y) is the
    study's two units side by side: each output is the unit of simulate() in its direction, with
    the masses and spring counts of the study file."""
    from platform_suspension.study.definition import load_study, paper_study_file

    study = load_study(paper_study_file("two-unit"))
    platform = load_platform("two_unit")
    assert np.diag(platform.mass_matrix).tolist() == [study.directions[a].mass_kg for a in "xy"]
    assert [platform.element(f"springs_{a}").count for a in "xy"] == [study.directions[a].springs for a in "xy"]
    # The study's passive optima (the file's values), and semi-active units: one scheme locates
    # each switching element's switches in the sub-steps the whole platform shares, so a switch
    # of one unit splits the other's step, a difference within the scheme's own error.
    semi_active = {"damper_x.model": "mr-bouc-wen", "damper_x.command": 1.08, "springs_x.k": 3005.4,
                   "damper_y.model": "skyhook", "damper_y.c_sky": 2500.0}
    cases = ((platform, Passive(K_UNIT, C_UNIT), Passive(3691.4, 1169.1), 1e-12),
             (platform.with_values(semi_active), MRBoucWen(3005.4, 1.08), Skyhook(3691.4, 2500.0), 1e-4))
    for structure, unit_x, unit_y, tolerance in cases:
        run = simulate_structure(structure, record, 20.0, start_s=10.0)
        m = run.metrics().outputs
        for axis, unit, mass in (("x", unit_x, 220.0), ("y", unit_y, 170.0)):
            ref = simulate(unit, mass, record.axis(axis), 20.0, start=10.0).metrics()
            assert m[f"seat_{axis}"].weighted_rms_acceleration_m_s2 == pytest.approx(ref.weighted_rms_acceleration,
                                                                                     rel=tolerance)
            assert m[f"seat_{axis}"].rms_travel_m == pytest.approx(ref.rms_relative_displacement, rel=tolerance)
    # The resonance of a linear design is its transfer function's peak; a semi-active one's the
    # run's estimate, over the bins the 1 Hz high-pass leaves resolved.
    passive = simulate_structure(platform, record, 20.0, start_s=10.0)
    r, method = passive.resonance("seat_x")
    f = np.geomspace(0.5, 20.0, 200001)
    t = np.abs(load_platform("unit").transmissibility(f, "platform"))
    assert method == "transfer function" and r.frequency_hz == pytest.approx(f[np.argmax(t)], rel=1e-4)
    assert r.transmissibility == pytest.approx(t.max(), rel=1e-9)
    estimate, method = run.resonance("seat_x")
    assert method == "H1 estimate" and estimate.frequency_hz >= 1.0


def _stop_force(d, dd, k, gap, c):
    if d > gap:
        return max(0.0, k * (d - gap) + c * dd)
    if d < -gap:
        return min(0.0, k * (d + gap) + c * dd)
    return 0.0


def test_end_stops_match_an_adaptive_reference():
    """Contacts, peak stop force and the deflection against SciPy's RK45 (rtol 1e-7) on the same
    (linearly interpolated) floor acceleration. That reference is within 1.3e-5 of the largest
    deflection and 4e-6 of the peak force of one with steps of at most 0.2 ms (rtol 1e-9)."""
    doc = tomllib.loads(platform_path("seat").read_text())
    doc["elements"]["end_stops"]["gap"] = 0.012
    seat = parse_platform(doc)
    fs = 200.0
    t = np.arange(int(3.5 * fs)) / fs  # 8 contacts
    floor = 3.0 * np.sin(2 * math.pi * 1.6 * t) * np.minimum(1.0, t / 2.0) + 0.8 * np.sin(2 * math.pi * 7.0 * t)
    rec = from_arrays(fs, z=floor, highpass_hz=0.0)
    run = simulate_structure(seat, rec, highpass_hz=0.0)
    base = run.base_acceleration[0]
    ks, cs, kc, cc = 12000.0, 800.0, 60000.0, 1500.0
    k_stop, gap, c_stop = 200000.0, 0.012, 500.0

    def rhs(time, y):
        a_b = np.interp(time, t, base)
        d, occ, dv, ov = y
        f_stop = _stop_force(d, dv, k_stop, gap, c_stop)
        f_cushion = kc * (occ - d) + cc * (ov - dv)
        acc_frame = (-ks * d - cs * dv - f_stop + f_cushion) / 20.0 - a_b
        acc_occ = -f_cushion / 60.0 - a_b
        return [dv, ov, acc_frame, acc_occ]

    sol = solve_ivp(rhs, (0.0, t[-1]), [0.0, 0.0, 0.0, 0.0], t_eval=t, rtol=1e-7, atol=1e-10)
    d_ref = sol.y[0]
    f_ref = np.array([_stop_force(d, dv, k_stop, gap, c_stop) for d, dv in zip(sol.y[0], sol.y[2])])
    contacts_ref = int(np.sum((np.abs(d_ref[1:]) > gap) & (np.abs(d_ref[:-1]) <= gap)))
    m = run.metrics().elements["end_stops"]
    assert contacts_ref > 4
    assert m.contacts == contacts_ref
    assert m.peak_force_N == pytest.approx(np.max(np.abs(f_ref)), rel=0.02)
    assert np.max(np.abs(run.deflection("end_stops") - d_ref)) < 0.01 * np.max(np.abs(d_ref))


@pytest.mark.parametrize("change, message", [
    (lambda d: d["elements"]["end_stops"].update(gap=0.0), "gap"),
    (lambda d: d["elements"]["suspension_spring"].update(k=-5.0), "k"),
    (lambda d: d["elements"]["suspension_spring"].update(kind="sprung"), "sprung"),
    (lambda d: d["elements"]["cushion_spring"].update(coordinate={"pelvis": 1.0, "frame": -1.0}), "pelvis"),
    (lambda d: d["outputs"]["seat"].update(axis="w"), "axis"),
    (lambda d: d["elements"]["suspension_damper"].update(model="magic"), "magic"),
    (lambda d: d["platform"].update(masses=[20.0]), "masses"),
    # A row a rigid motion with the base does not cancel: the spring would hold the platform's
    # rigid motion with the floor.
    (lambda d: d["elements"]["suspension_spring"].update(coordinate={"frame": 1.0}), "rigid"),
    # A point's total value takes each axis once.
    (lambda d: d["outputs"].update(frame={"acceleration": {"frame": 1.0}, "axis": "z", "point": "seat"},
                                   seat={**d["outputs"]["seat"], "point": "seat"}), "both along z"),
])
def test_bad_platform_files_name_the_problem(change, message):
    doc = tomllib.loads(platform_path("seat").read_text())
    bad = copy.deepcopy(doc)
    change(bad)
    with pytest.raises(InputError, match=message):
        parse_platform(bad)


def test_a_batch_runs_designs_clear_of_their_stops_exactly(record):
    """A seat batch: designs whose travel stays inside the end stops' gaps by the linear path,
    those that reach a stop by the scheme; each as its single run (the scheme) gives it."""
    doc = tomllib.loads(platform_path("seat").read_text())
    doc["elements"]["end_stops"]["gap"] = 0.0025
    seat = parse_platform(doc)
    ks = np.array([6000.0, 12000.0, 60000.0])
    batch = simulate_structure_batch(seat, {"suspension_spring.k": ks}, record, 10.0, start_s=10.0)
    contacts = []
    for i, k in enumerate(ks):
        one = simulate_structure(seat.with_values({"suspension_spring.k": k}), record, 10.0, start_s=10.0).metrics()
        contacts.append(one.elements["end_stops"].contacts)
        assert batch.weighted_rms_acceleration[0, i] == pytest.approx(
            one.outputs["seat"].weighted_rms_acceleration_m_s2, rel=1e-4)
        assert batch.peak("seat")[i] == pytest.approx(one.outputs["seat"].peak_travel_m, rel=1e-3)
    # The soft design reaches its stops, the stiff one does not: both paths are exercised.
    assert contacts[0] > 0 and contacts[-1] == 0


def test_plate_file_is_the_plate_structure_of_the_default_geometry():
    """The packaged plate.toml is what plate_structure builds from the default geometry and the
    study's Table 1 passive optimum: the same mass matrix, elements (rows, counts, values) and
    outputs to 1e-12; and its stiffness matrix is the plate model's sum k g g^T."""
    from platform_suspension.models.plate import PlateSuspension, attachment_jacobian, default_plate_geometry
    from platform_suspension.simulation.plate import plate_structure

    g = default_plate_geometry()
    built = plate_structure(PlateSuspension(Passive(4119.7, 1108.8), Passive(3691.4, 1169.1), g))
    plate = load_platform("plate")
    assert (built.coordinates, built.base) == (plate.coordinates, plate.base)
    np.testing.assert_allclose(built.mass_matrix, plate.mass_matrix, rtol=1e-12, atol=0.0)
    assert [e.name for e in built.elements] == [e.name for e in plate.elements]
    for a, b in zip(built.elements, plate.elements):
        assert (a.kind, a.count, a.model, sorted(a.row), sorted(a.values)) == (
            b.kind, b.count, b.model, sorted(b.row), sorted(b.values))
        assert [a.row[k] for k in sorted(a.row)] == pytest.approx([b.row[k] for k in sorted(b.row)], rel=1e-12)
        numbers = [k for k in a.values if k != "model"]
        assert [a.values[k] for k in numbers] == pytest.approx([b.values[k] for k in numbers], rel=1e-12)
    assert [(o.name, o.axis, sorted(o.acceleration)) for o in built.outputs] == [
        (o.name, o.axis, sorted(o.acceleration)) for o in plate.outputs]
    for a, b in zip(built.outputs, plate.outputs):
        assert [a.acceleration[k] for k in sorted(a.acceleration)] == pytest.approx(
            [b.acceleration[k] for k in sorted(b.acceleration)], rel=1e-12)
    rows = attachment_jacobian(g.springs, g.com)
    k = np.array([4119.7 if s.axis == "x" else 3691.4 for s in g.springs])
    assert plate.stiffness_matrix() == pytest.approx((rows.T * k) @ rows, rel=1e-12, abs=1e-9)
