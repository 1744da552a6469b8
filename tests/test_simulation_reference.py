"""The compiled engine against the independent SciPy implementation of the same equations."""

import numpy as np
import pytest

from platform_suspension.errors import InputError
from platform_suspension.excitation import from_arrays
from platform_suspension.simulation import simulate
from platform_suspension.simulation.reference import simulate_reference
from platform_suspension.models import MRBoucWen, MRLuGre, Passive, Skyhook

FS = 400.0


@pytest.fixture(scope="module")
def base():
    """Random band-limited (1.5-15 Hz) base acceleration, 8 s, x and y."""
    rng = np.random.default_rng(7)
    n = int(8 * FS)
    f = np.fft.rfftfreq(n, 1 / FS)
    spectrum = rng.standard_normal(f.size) + 1j * rng.standard_normal(f.size)
    spectrum[(f < 1.5) | (f > 15.0)] = 0.0
    a = np.fft.irfft(spectrum, n)
    a /= a.std()
    return from_arrays(FS, x=a, y=0.8 * a)


CASES = {
    "passive": (Passive(4119.7, 1108.8), 220.0, "x"),
    "skyhook": (Skyhook(4119.7, 1500.0), 220.0, "x"),
    "skyhook strong": (Skyhook(3691.4, 3000.0), 170.0, "y"),
    "bouc-wen": (MRBoucWen(3005.4, 1.08, parameter_set="spencer_1997_sd1000", force_scale=0.05), 220.0, "x"),
    "bouc-wen with lag": (MRBoucWen(3005.4, 1.08, parameter_set="spencer_1997_sd1000", force_scale=0.05,
                                    command_lag=1 / 190), 220.0, "x"),
    "lugre": (MRLuGre(3010.7, 1.0, parameter_set="lord_rd1097_lugre_assumed"), 170.0, "y"),
    "lugre default set": (MRLuGre(3010.7, 1.0), 170.0, "y"),
    "lugre with lag": (MRLuGre(3010.7, 3.02, parameter_set="lord_rd1097_lugre_assumed", command_lag=0.01),
                       170.0, "y"),
}


@pytest.mark.parametrize("name", list(CASES))
def test_compiled_matches_scipy_reference(base, name):
    suspension, mass, axis = CASES[name]
    motion = base.axis(axis)
    ref = simulate_reference(suspension, mass, motion, 2.0, start=2.0)
    res = simulate(suspension, mass, motion, 2.0, start=2.0)
    m, mr = res.metrics(), ref.metrics()
    # The study's metrics within 0.5 % (the requirement); in fact within 1e-3.
    assert m.weighted_rms_acceleration == pytest.approx(mr.weighted_rms_acceleration, rel=1e-3)
    assert m.rms_relative_displacement == pytest.approx(mr.rms_relative_displacement, rel=1e-3)
    assert m.damper_force_rms == pytest.approx(mr.damper_force_rms, rel=5e-3)
    # The histories themselves, not only their RMS.
    scale = np.abs(ref.relative_displacement).max()
    assert np.abs(res.relative_displacement - ref.relative_displacement).max() < 5e-3 * scale
    assert res.static_offset == pytest.approx(ref.static_offset, rel=1e-14)
    np.testing.assert_allclose(res.time, ref.time)


def test_reference_stops_when_it_stalls(base):
    from platform_suspension.errors import SimulationError

    with pytest.raises(SimulationError, match="stalled"):
        simulate_reference(Skyhook(4119.7, 1500.0), 220.0, base.axis("x"), 1.0, max_evaluations_per_sample=2)


def test_reference_refuses_a_pure_delay(base):
    with pytest.raises(InputError, match="delay"):
        simulate_reference(MRLuGre(3000.0, 1.0, delay=0.01), 170.0, base.axis("y"), 1.0)
