"""A damper model defined outside the package runs in every solver, like a built-in one."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from numba import njit

from platform_suspension import simulate
from platform_suspension.errors import InputError
from platform_suspension.models import DamperModel, DamperSuspension, Passive
from platform_suspension.models import damper_model as dm
from platform_suspension.models.plate import PlateSuspension
from platform_suspension.simulation import simulate_batch
from platform_suspension.simulation.plate import simulate_plate
from platform_suspension.simulation.reference import simulate_reference

ROOT = Path(__file__).resolve().parents[1]

# The kernels' form for laws as function values compiles on first use: one worker compiles it.
pytestmark = pytest.mark.xdist_group("laws-as-function-values")


@njit(dm.FORCE_SIGNATURE, cache=True)
def _bilinear_force(p, cc, r, rdot, v_abs, level, y, z):
    return (p[0] if rdot > 0.0 else p[1]) * rdot, 0.0


BILINEAR = DamperModel(name="bilinear", force=_bilinear_force, parameters=("c_extension", "c_compression"),
                       parameter_units=("N s/m", "N s/m"))


def _bilinear(k, c_ext, c_comp):
    return DamperSuspension(BILINEAR, k=k, parameters={"c_extension": c_ext, "c_compression": c_comp})


def test_equal_coefficients_give_the_passive_unit(record):
    # The same physical law written twice: c (x' - u') either way (a custom force, the passive
    # damper's in the damping matrix: equal to rounding).
    base = record.axis("x")
    custom = simulate(_bilinear(4119.7, 1108.8, 1108.8), 220.0, base, 4.0, start=10.0)
    passive = simulate(Passive(4119.7, 1108.8), 220.0, base, 4.0, start=10.0)
    scale = np.max(np.abs(passive.acceleration))
    np.testing.assert_allclose(custom.acceleration, passive.acceleration, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(custom.relative_displacement, passive.relative_displacement, rtol=0,
                               atol=1e-12 * np.max(np.abs(passive.relative_displacement)))


def test_on_the_plate_and_in_a_batch(record):
    design = _bilinear(4119.7, 1500.0, 700.0)
    plate = simulate_plate(PlateSuspension(x=design, y=design), record, 3.0, start=10.0)
    passive = simulate_plate(PlateSuspension(x=Passive(4119.7, 1100.0), y=Passive(4119.7, 1100.0)), record, 3.0,
                             start=10.0)
    # Different laws, comparable motion: same order of magnitude, not the same numbers.
    assert 0.5 < plate.metrics().total_value / passive.metrics().total_value < 2.0
    assert plate.metrics().total_value != passive.metrics().total_value
    single = simulate(design, 220.0, record.axis("x"), 3.0, start=10.0).metrics()
    batch = simulate_batch(design, {"k": [4119.7, 5000.0]}, 220.0, record.axis("x"), 3.0, start=10.0)
    assert batch.weighted_rms_acceleration[0] == pytest.approx(single.weighted_rms_acceleration, rel=1e-13)
    assert batch.rms_relative_displacement[0] == pytest.approx(single.rms_relative_displacement, rel=1e-13)


def test_on_the_plate_equal_coefficients_give_the_passive_plate(record):
    # Each of a direction's two plate dampers carries half its unit's damper: a model written
    # outside the package through a factor on its force (the element's force_scale), a viscous
    # one through its coefficient (the damping matrix). The same law c d' either way.
    custom = simulate_plate(PlateSuspension(_bilinear(4119.7, 1108.8, 1108.8), _bilinear(3691.4, 1169.1, 1169.1)),
                            record, 3.0, start=10.0)
    passive = simulate_plate(PlateSuspension(Passive(4119.7, 1108.8), Passive(3691.4, 1169.1)), record, 3.0,
                             start=10.0)
    assert custom.substeps == passive.substeps
    np.testing.assert_allclose(custom.seat_acceleration, passive.seat_acceleration, rtol=0, atol=1e-9)
    np.testing.assert_allclose(custom.damper_force, passive.damper_force, rtol=0, atol=1e-6)
    assert np.max(np.abs(passive.damper_force)) > 10.0


def test_the_scipy_reference_reads_the_same_definition(record):
    design = _bilinear(4119.7, 1500.0, 700.0)
    base = record.axis("x")
    compiled = simulate(design, 220.0, base, 3.0, start=10.0).metrics()
    reference = simulate_reference(design, 220.0, base, 3.0, start=10.0).metrics()
    assert compiled.weighted_rms_acceleration == pytest.approx(reference.weighted_rms_acceleration, rel=2e-3)
    assert compiled.rms_relative_displacement == pytest.approx(reference.rms_relative_displacement, rel=2e-3)


def test_a_law_without_the_fixed_signature_is_refused_in_one_line():
    @njit
    def loose(p, cc, r, rdot, v_abs, level, y, z):
        return rdot, 0.0

    with pytest.raises(InputError, match="FORCE_SIGNATURE") as info:
        DamperModel(name="loose", force=loose)
    assert "\n" not in str(info.value)


def test_the_example_prints_one_json_line():
    run = subprocess.run([sys.executable, str(ROOT / "examples" / "custom_damper.py")], capture_output=True,
                         text=True, check=True, timeout=600)
    lines = run.stdout.strip().splitlines()
    assert len(lines) == 1
    out = json.loads(lines[0])
    assert set(out["unit"]) == {"weighted_rms_acceleration_m_s2", "rms_relative_displacement_m", "window_start_s",
                                "duration_s"}
    assert out["unit"]["window_start_s"] == 10.0 and out["unit"]["duration_s"] == 20.0
    assert out["batch"]["max_abs_difference"] < 1e-15
    assert 0.05 < out["unit"]["weighted_rms_acceleration_m_s2"] < 1.0
    assert out["plate"]["a_v_m_s2"] > 0.0
    # The unit as a platform file, by the other scheme (driven by the acceleration): the same
    # metrics within the two schemes' difference.
    assert out["platform_file"]["weighted_rms_acceleration_m_s2"] == pytest.approx(
        out["unit"]["weighted_rms_acceleration_m_s2"], rel=1e-3)
    assert out["platform_file"]["rms_relative_displacement_m"] == pytest.approx(
        out["unit"]["rms_relative_displacement_m"], rel=1e-3)


def _unit_with(values):
    from platform_suspension.platforms.files import load_platform

    unit = load_platform("unit")
    return unit.with_values({"damper.model": values.pop("model"), **{f"damper.{k}": v for k, v in values.items()}})


def test_on_a_platform_file_equal_coefficients_give_the_passive_element(record):
    # The same law c d' as an element of the scheme (its force through the element loop) and as
    # the viscous element (the scheme's damping matrix): the same run to rounding.
    from platform_suspension.simulation.structure_run import simulate_structure

    custom = _unit_with({"model": BILINEAR, "parameters": {"c_extension": 1108.8, "c_compression": 1108.8}})
    passive = _unit_with({"model": "passive", "c": 1108.8})
    a = simulate_structure(custom, record, 4.0, start_s=10.0, highpass_hz=1.0)
    b = simulate_structure(passive, record, 4.0, start_s=10.0, highpass_hz=1.0)
    assert a.substeps == b.substeps
    np.testing.assert_allclose(a.output_acceleration, b.output_acceleration, rtol=0, atol=1e-9)
    np.testing.assert_allclose(a.force("damper"), 1108.8 * b.relative_velocities[0], rtol=0, atol=1e-6)
    ma, mb = a.metrics(), b.metrics()
    assert ma.outputs["platform"].weighted_rms_acceleration_m_s2 == pytest.approx(
        mb.outputs["platform"].weighted_rms_acceleration_m_s2, rel=1e-10)
    json.dumps(custom.describe())  # the model by its name


def test_on_a_platform_file_a_batch_is_its_single_runs_and_the_law_acts(record):
    from platform_suspension.simulation.structure_run import simulate_structure, simulate_structure_batch

    custom = _unit_with({"model": BILINEAR, "parameters": {"c_extension": 1500.0, "c_compression": 700.0}})
    ks = [3000.0, 4119.7]
    batch = simulate_structure_batch(custom, {"springs.k": ks}, record, 4.0, start_s=10.0, highpass_hz=1.0)
    assert not batch.linear
    for i, k in enumerate(ks):
        single = simulate_structure(custom.with_values({"springs.k": k}), record, 4.0, start_s=10.0,
                                    highpass_hz=1.0, substeps=batch.substeps).metrics()
        assert batch.output("platform")[i] == pytest.approx(
            single.outputs["platform"].weighted_rms_acceleration_m_s2, rel=1e-12)
    run = simulate_structure(custom, record, 4.0, start_s=10.0, highpass_hz=1.0)
    f, v = run.force("damper"), custom.coordinate_row(custom.element("damper").row) @ run.relative_velocities
    # Extension (d' > 0) at 1500 N s/m, compression at 700 N s/m.
    np.testing.assert_allclose(f[v > 0], 1500.0 * v[v > 0], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(f[v < 0], 700.0 * v[v < 0], rtol=1e-9, atol=1e-9)


def test_a_platform_file_element_with_a_model_of_its_own_names_its_values():
    with pytest.raises(InputError, match="c does not apply to a bilinear"):
        _unit_with({"model": BILINEAR, "c": 1000.0})
