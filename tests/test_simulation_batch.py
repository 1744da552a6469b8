"""simulate_batch: single runs' numbers, deterministic; simulate/simulate_batch input errors."""

import warnings

import numpy as np
import pytest

from platform_suspension.errors import InputError, SimulationError
from platform_suspension.excitation import from_arrays
from platform_suspension.simulation import simulate, simulate_batch
from platform_suspension.models import CommandRangeWarning, MRBoucWen, MRLuGre, Passive, Skyhook

FS = 400.0


@pytest.fixture(scope="module")
def record():
    rng = np.random.default_rng(1)
    t = np.arange(int(12 * FS)) / FS
    a = 0.8 * np.sin(2 * np.pi * 2.418 * t) + 0.4 * rng.standard_normal(t.size)
    return from_arrays(FS, x=a, y=0.9 * a)


TEMPLATES = {
    "passive": (Passive(4000.0, 1000.0), {"k": np.linspace(3000, 6000, 5), "c": np.linspace(300, 2500, 5)}, 220.0, "x"),
    "skyhook": (Skyhook(4000.0, 1000.0), {"k": np.linspace(3000, 6000, 5), "c_sky": np.linspace(0, 5000, 5)}, 220.0, "x"),
    "bouc-wen": (MRBoucWen(4000.0, 1.0, command_lag=0.002), {"k": np.linspace(3000, 6000, 5),
                                                             "command": np.linspace(0, 2.25, 5)}, 220.0, "x"),
    "lugre": (MRLuGre(4000.0, 1.0, delay=0.004), {"command": np.linspace(0, 4, 5)}, 170.0, "y"),
}


@pytest.mark.parametrize("name", list(TEMPLATES))
def test_batch_gives_the_single_runs_numbers_and_is_deterministic(record, name):
    template, designs, mass, axis = TEMPLATES[name]
    base = record.axis(axis)
    batch = simulate_batch(template, designs, mass, base, 8.0, start=2.0)
    again = simulate_batch(template, designs, mass, base, 8.0, start=2.0)
    assert batch.n_candidates == 5
    np.testing.assert_array_equal(batch.weighted_rms_acceleration, again.weighted_rms_acceleration)
    np.testing.assert_array_equal(batch.rms_relative_displacement, again.rms_relative_displacement)
    for i in range(batch.n_candidates):
        design = template.replace(**{key: float(values[i]) for key, values in designs.items()})
        single = simulate(design, mass, base, 8.0, start=2.0).metrics()
        if name == "passive":
            # The batch's exact discretisation against the single run's RK4 (its error ~1e-10 here),
            # the batch's weighting a recursive filter (within 1e-4 of the exact one on this white
            # noise up to fs / 2, where the bilinear transform compresses the band).
            assert single.weighted_rms_acceleration == pytest.approx(batch.weighted_rms_acceleration[i], rel=1e-4)
            assert single.rms_relative_displacement == pytest.approx(batch.rms_relative_displacement[i], rel=1e-8)
        else:  # the same scheme: equal but for the order of a sum
            assert single.weighted_rms_acceleration == pytest.approx(batch.weighted_rms_acceleration[i], rel=1e-13)
            assert single.rms_relative_displacement == pytest.approx(batch.rms_relative_displacement[i], rel=1e-13)
    assert len(set(batch.weighted_rms_acceleration)) == 5  # the designs do differ


def test_batch_results_do_not_depend_on_the_number_of_threads(record):
    import numba

    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("one numba thread on this machine: nothing to compare with")
    template, designs, mass, axis = TEMPLATES["bouc-wen"]
    n0 = numba.get_num_threads()
    results = {}
    try:
        for n in (1, 2):
            numba.set_num_threads(n)
            results[n] = simulate_batch(template, designs, mass, record.axis(axis), 4.0)
    finally:
        numba.set_num_threads(n0)
    np.testing.assert_array_equal(results[1].weighted_rms_acceleration, results[2].weighted_rms_acceleration)
    np.testing.assert_array_equal(results[1].rms_relative_displacement, results[2].rms_relative_displacement)


def test_batch_larger_than_one_block(record, monkeypatch):
    from platform_suspension.simulation import structure_run

    designs = {"k": np.linspace(3000, 6000, 7), "c_sky": np.full(7, 900.0)}
    whole = simulate_batch(Skyhook(4000.0, 900.0), designs, 220.0, record.axis("x"), 3.0)
    monkeypatch.setattr(structure_run, "BLOCK_BYTES", 8 * 1200 * 3)  # three candidates per block
    blocks = simulate_batch(Skyhook(4000.0, 900.0), designs, 220.0, record.axis("x"), 3.0)
    np.testing.assert_array_equal(whole.weighted_rms_acceleration, blocks.weighted_rms_acceleration)
    np.testing.assert_array_equal(whole.rms_relative_displacement, blocks.rms_relative_displacement)


def test_metrics_definitions(record):
    res = simulate(Passive(4000.0, 1000.0), 220.0, record.axis("x"), 6.0)
    m = res.metrics()
    assert m.rms_relative_displacement == pytest.approx(np.sqrt(np.mean(res.relative_displacement ** 2)), rel=1e-12)
    assert m.peak_relative_displacement == np.abs(res.relative_displacement).max()
    assert m.damper_force_peak == np.abs(res.damper_force).max()
    assert m.damper_force_rms == pytest.approx(np.sqrt(np.mean(res.damper_force ** 2)), rel=1e-12)
    assert res.n_samples == 2400 and res.fs == FS
    with pytest.raises(ValueError):
        res.acceleration[0] = 1.0  # histories are read-only


def test_bouc_wen_starts_at_static_equilibrium(record):
    damper = MRBoucWen(3000.0, 1.0, parameter_set="spencer_1997_sd1000", force_scale=0.05)
    p = damper.damper_parameters()
    r_eq = p["k1"] * p["x0"] / (4 * 3000.0 + p["k1"])
    assert damper.static_offset == pytest.approx(r_eq, rel=1e-15)
    # A base at rest: the unit stays at its static equilibrium (no drift from the preload).
    still = from_arrays(FS, x=np.zeros(800)).axis("x")
    res = simulate(damper, 220.0, still)
    assert res.static_offset == pytest.approx(r_eq, rel=1e-15)
    assert np.abs(res.relative_displacement).max() < 1e-15
    assert np.abs(res.acceleration).max() < 1e-12
    # The accumulator force is balanced by the springs: F = -4k r_eq.
    np.testing.assert_allclose(res.damper_force, -4 * 3000.0 * r_eq, rtol=1e-12)


# --------------------------------------------------------------------------- bad input

def test_bad_inputs_raise_one_line_input_errors(record):
    base = record.axis("x")
    cases = [
        (lambda: simulate(Passive(4000.0, 1000.0), 0.0, base), "mass"),
        (lambda: simulate(Passive(4000.0, 1000.0), -5.0, base), "mass"),
        (lambda: simulate(Passive(4000.0, 1000.0), 220.0, base, 13.0), "record is 12 s long"),
        (lambda: simulate(Passive(4000.0, 1000.0), 220.0, base, 5.0, start=10.0), "record is 12 s long"),
        (lambda: simulate(Passive(4000.0, 1000.0), 220.0, record), "AxisMotion"),
        (lambda: simulate(Passive(4000.0, 1000.0), 220.0, base, substeps=0), "substeps"),
        (lambda: simulate("passive", 220.0, base), "suspension must be"),
        (lambda: simulate_batch(Passive(4000.0, 1000.0), {"k": [1, 2], "c": [1]}, 220.0, base), "values"),
        (lambda: simulate_batch(Passive(4000.0, 1000.0), {"command": [1.0]}, 220.0, base), "no design variable"),
        (lambda: simulate_batch(Passive(4000.0, 1000.0), {}, 220.0, base), "designs must map"),
        (lambda: simulate_batch(Passive(4000.0, 1000.0), {"k": [4000.0, -1.0]}, 220.0, base), "candidate 1"),
        (lambda: simulate_batch(Passive(4000.0, 1000.0), {"c": [np.nan]}, 220.0, base), "not finite"),
        (lambda: simulate_batch(MRBoucWen(4000.0, 1.0), {"command": [1.0, -0.5]}, 220.0, base), "candidate 1"),
        (lambda: simulate_batch(Passive(4000.0, 1000.0), {"k": [4000.0]}, 220.0, base, 20.0), "record is 12 s long"),
    ]
    for call, fragment in cases:
        with pytest.raises(InputError, match=fragment) as info:
            call()
        assert "\n" not in str(info.value)


def test_commands_above_the_identified_range_warn_with_the_excess(record):
    base = record.axis("x")
    with pytest.warns(CommandRangeWarning, match=r"2 of 3 candidates .* by up to 0\.75 V \(33\.3 %\)"):
        simulate_batch(MRBoucWen(4000.0, 1.0), {"command": [1.0, 2.5, 3.0]}, 220.0, base, 2.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        simulate_batch(MRBoucWen(4000.0, 1.0), {"command": [0.0, 2.25]}, 220.0, base, 2.0)


def test_a_command_above_the_range_is_warned_of_once_where_the_design_is_made(record):
    from platform_suspension.simulation.structure import Element, Output, Structure
    from platform_suspension.simulation.structure_run import simulate_structure

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        design = MRBoucWen(4000.0, 3.0)
        simulate(design, 220.0, record.axis("x"), 2.0)
        row = {"platform": 1.0, "x": -1.0}
        structure = Structure("unit", ("platform",), [[220.0]], ("x",), (
            Element("springs", "spring", row, {"k": 16000.0}),
            Element("damper", "damper", row, {"model": "mr-bouc-wen", "command": 3.0})),
            (Output("seat", {"platform": 1.0}, "x"),))
        simulate_structure(structure, record, 2.0)
    notices = [w for w in caught if issubclass(w.category, CommandRangeWarning)]
    # One when the design is made, one when the structure is built; none from the runs.
    assert len(notices) == 2, [str(w.message) for w in notices]
    assert all("above the range" in str(w.message) for w in notices)


def test_divergence_is_a_simulation_error_naming_the_design(record):
    # c / m = 1e6 1/s with a forced 1.25 ms sub-step: explicit RK4 is unstable, by construction.
    with pytest.raises(SimulationError, match=r"Passive\(k=1000 N/m, c=1e\+06 N s/m\) diverged at t = .*\(substeps=4 or more\)"):
        simulate(Passive(1000.0, 1e6), 1.0, record.axis("x"), 2.0, substeps=2)
    # A batch of passive designs is exact (it cannot diverge); a skyhook's runs the same RK4.
    with pytest.raises(SimulationError, match=r"candidate 1: Skyhook\(k=1000 N/m, c_sky=1e\+06 N s/m\) diverged"):
        simulate_batch(Skyhook(1000.0, 1.0), {"c_sky": [10.0, 1e6]}, 1.0, record.axis("x"), 2.0, substeps=2)
    exact = simulate_batch(Passive(1000.0, 1.0), {"c": [10.0, 1e6]}, 1.0, record.axis("x"), 2.0, substeps=2)
    assert np.all(np.isfinite(exact.weighted_rms_acceleration))


def test_a_near_rigid_damper_gets_enough_default_substeps_and_the_rest_keep_theirs(record):
    from platform_suspension.simulation import default_substeps
    from platform_suspension.simulation.engine import MAX_STEP_RATE_PRODUCT

    base = record.axis("x")
    stiff = Passive(4000.0, 1e6)
    n = default_substeps(stiff, 220.0, base.fs)
    assert n % 2 == 0 and (1e6 / 220.0) / (base.fs * n) <= MAX_STEP_RATE_PRODUCT
    run = simulate(stiff, 220.0, base, 2.0)
    assert run.substeps == n and np.all(np.isfinite(run.acceleration))
    # Near-rigid: the platform follows the floor.
    assert np.sqrt(np.mean(run.relative_displacement ** 2)) < 0.02 * np.sqrt(np.mean(base.displacement ** 2))
    # The study's designs keep the model's default (2 at 400 samples/s), single and batch alike.
    assert default_substeps(Passive(3000.0, 3000.0), 170.0, base.fs) == 2
    batch = simulate_batch(Passive(4000.0, 1.0), {"c": [1000.0, 1e6]}, 220.0, base, 2.0)
    assert np.all(np.isfinite(batch.weighted_rms_acceleration))
    # The batch's exact discretisation against RK4 at h c / m = 0.5 (its error ~1e-4 there).
    alone = simulate(Passive(4000.0, 1e6), 220.0, base, 2.0).metrics()
    assert batch.weighted_rms_acceleration[1] == pytest.approx(alone.weighted_rms_acceleration, rel=1e-3)
    small = simulate_batch(Passive(4000.0, 1.0), {"c": [500.0, 3000.0]}, 220.0, base, 2.0)
    assert small.weighted_rms_acceleration[0] == pytest.approx(
        simulate(Passive(4000.0, 500.0), 220.0, base, 2.0).metrics().weighted_rms_acceleration, rel=1e-4)


def test_plot_shows_displacement_acceleration_and_force(record):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    res = simulate(MRLuGre(3010.7, 3.02), 170.0, record.axis("y"), 2.0)
    fig = res.plot()
    try:
        axes = fig.get_axes()
        assert len(axes) == 3
        assert [a.get_ylabel().split(" ")[0] for a in axes] == ["displacement", "acceleration", "damper"]
        assert "MRLuGre" in axes[0].get_title()
        np.testing.assert_allclose(axes[2].get_lines()[0].get_ydata(), res.damper_force)
    finally:
        plt.close(fig)
