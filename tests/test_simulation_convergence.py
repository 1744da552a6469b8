"""Step-size convergence of the compiled scheme, model by model.

Each model is run on the same 6 s of a random base motion with 2, 4, 8, 16 sub-steps per
sample and compared with a run at 256 sub-steps. The errors must shrink at least at the
order the scheme is designed for (the scheme's module docstring) and be small at the default.
"""

import numpy as np
import pytest

from platform_suspension.excitation import from_arrays
from platform_suspension.simulation import default_substeps, simulate
from platform_suspension.models import MRBoucWen, MRLuGre, Passive, Skyhook

FS = 400.0


@pytest.fixture(scope="module")
def base():
    """Digging line (2.418 Hz) over 1.2-25 Hz random acceleration, 10 s."""
    rng = np.random.default_rng(3)
    n = int(10 * FS)
    t = np.arange(n) / FS
    f = np.fft.rfftfreq(n, 1 / FS)
    spectrum = rng.standard_normal(f.size) + 1j * rng.standard_normal(f.size)
    spectrum[(f < 1.2) | (f > 25.0)] = 0.0
    noise = np.fft.irfft(spectrum, n)
    a = 0.4 * noise / noise.std() + 0.8 * np.sin(2 * np.pi * 2.418 * t)
    return from_arrays(FS, x=a).axis("x")


# name: (model, mass, minimum error ratio per halving of the step for the histories and for
# the metrics, error of the metrics at the default sub-steps).
# Orders: passive RK4 (ratio 16); LuGre exponential mid-point (2: ratio 4 on the metrics; the
# largest pointwise error, at the switches, falls at least at first order); Bouc-Wen
# extrapolated implicit Euler with event location (between 1 and 2); skyhook 1 or better
# (its sliding motion chatters at the sub-step rate).
CASES = {
    "passive": (Passive(4119.7, 1108.8), 220.0, (12.0, 12.0), 1e-9),
    "skyhook": (Skyhook(4119.7, 2500.0), 220.0, (1.8, 1.8), 1e-4),
    "bouc-wen": (MRBoucWen(3005.4, 1.08, parameter_set="spencer_1997_sd1000", force_scale=0.06), 220.0,
                 (1.9, 1.9), 2e-3),
    "bouc-wen full command": (MRBoucWen(3005.4, 2.25, parameter_set="spencer_1997_sd1000", force_scale=0.06),
                              220.0, (1.9, 1.9), 2e-3),
    "lugre": (MRLuGre(3010.7, 3.02, parameter_set="lord_rd1097_lugre_assumed"), 170.0, (1.8, 2.8), 1e-4),
    "lugre low command": (MRLuGre(3010.7, 1.0, parameter_set="lord_rd1097_lugre_assumed"), 170.0, (1.8, 2.8),
                          1e-4),
}


def errors(result, ref):
    """Largest relative deviation of the histories and of the study's metrics."""
    hist = max(
        np.abs(result.relative_displacement - ref.relative_displacement).max() / np.abs(ref.relative_displacement).max(),
        np.abs(result.acceleration - ref.acceleration).max() / np.abs(ref.acceleration).max(),
    )
    m, mr = result.metrics(), ref.metrics()
    metric = max(abs(m.weighted_rms_acceleration / mr.weighted_rms_acceleration - 1),
                 abs(m.rms_relative_displacement / mr.rms_relative_displacement - 1))
    return hist, metric


@pytest.mark.parametrize("name", list(CASES))
def test_errors_shrink_at_the_scheme_order(base, name):
    suspension, mass, (ratio_hist, ratio_metric), at_default = CASES[name]
    ref = simulate(suspension, mass, base, 6.0, start=2.0, substeps=256)
    steps = (2, 4, 8) if name == "passive" else (2, 4, 8, 16)  # passive reaches round-off beyond
    errs = [errors(simulate(suspension, mass, base, 6.0, start=2.0, substeps=s), ref) for s in steps]
    for coarse, fine in zip(errs[:-1], errs[1:]):
        assert fine[0] * ratio_hist <= coarse[0], (name, errs)
        assert fine[1] * ratio_metric <= coarse[1] or fine[1] < 1e-12, (name, errs)
    default = default_substeps(suspension, mass, FS)
    assert default == 2
    assert errs[steps.index(default)][1] < at_default


def test_bouc_wen_converges_to_the_same_solution_with_a_command_lag(base):
    # The lag makes the command continuous: the switch transients are then smooth and the
    # Bouc-Wen scheme reaches its second order.
    suspension = MRBoucWen(3005.4, 2.0, parameter_set="spencer_1997_sd1000", force_scale=0.06,
                           command_lag=1 / 190)
    ref = simulate(suspension, 220.0, base, 6.0, start=2.0, substeps=256)
    errs = [errors(simulate(suspension, 220.0, base, 6.0, start=2.0, substeps=s), ref)[0] for s in (2, 4, 8, 16)]
    for coarse, fine in zip(errs[:-1], errs[1:]):
        assert fine * 2.5 <= coarse, errs
