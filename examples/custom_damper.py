"""A damper model written outside the package runs wherever a built-in one does.

A bilinear viscous damper, 1500 N s/m while the relative velocity x' - u' is positive
(extension) and 700 N s/m otherwise, defined here through the documented extension API
(:mod:`platform_suspension.models.damper_model`), then run

* on the study's 220 kg x unit (four springs of k = 4119.7 N/m each) on the embedded cabin
  record over the study's window (from 10 s, 20 s),
* on the 3-DOF plate (the same damper in x and y),
* as a batch of the same design (equal to the single run but for the order of a sum), and
* on the packaged platform file ``unit`` (the same unit as data: its damper element given this
  model), by the element scheme, driven by the record's acceleration.

Prints one JSON line. Run: ``.venv/bin/python examples/custom_damper.py``.
"""

import json

from numba import njit

import platform_suspension as ps
from platform_suspension import excitation
from platform_suspension.models import DamperModel, DamperSuspension
from platform_suspension.models import damper_model as dm
from platform_suspension.models.plate import PlateSuspension
from platform_suspension.simulation import simulate_batch
from platform_suspension.platforms.files import load_platform
from platform_suspension.simulation.plate import simulate_plate
from platform_suspension.simulation.structure_run import simulate_structure

MASS_KG = 220.0          # the study's lower part (x)
K_N_PER_M = 4119.7       # one of its four springs (the paper's passive optimum)
WINDOW_START_S = 10.0    # the study's window: T = 20 s from 10 s
DURATION_S = 20.0


@njit(dm.FORCE_SIGNATURE, cache=True)
def bilinear_force(p, cc, r, rdot, v_abs, level, y, z):
    """Force [N]: p[0] (extension) or p[1] (compression) times the relative velocity."""
    return (p[0] if rdot > 0.0 else p[1]) * rdot, 0.0


BILINEAR = DamperModel(
    name="bilinear viscous",
    force=bilinear_force,
    level="c",
    parameters=("c_extension", "c_compression"),
    parameter_units=("N s/m", "N s/m"),
    description="viscous damper with different extension and compression coefficients",
)


def main() -> dict:
    record = excitation.excavator_cabin()
    design = DamperSuspension(BILINEAR, k=K_N_PER_M, parameters={"c_extension": 1500.0, "c_compression": 700.0})

    unit = ps.simulate(design, MASS_KG, record.axis("x"), duration=DURATION_S, start=WINDOW_START_S)
    unit_metrics = unit.metrics()

    plate = simulate_plate(PlateSuspension(x=design, y=design), record, DURATION_S, start=WINDOW_START_S)

    batch = simulate_batch(design, {"k": [K_N_PER_M, K_N_PER_M]}, MASS_KG, record.axis("x"), DURATION_S,
                           start=WINDOW_START_S)
    unit_file = load_platform("unit").with_values({
        "springs.k": K_N_PER_M, "damper.model": BILINEAR,
        "damper.parameters": {"c_extension": 1500.0, "c_compression": 700.0}})
    as_data = simulate_structure(unit_file, record, DURATION_S, start_s=WINDOW_START_S).metrics()

    difference = max(
        float(abs(batch.weighted_rms_acceleration - unit_metrics.weighted_rms_acceleration).max()),
        float(abs(batch.rms_relative_displacement - unit_metrics.rms_relative_displacement).max()),
    )
    return {
        "unit": {
            "weighted_rms_acceleration_m_s2": float(unit_metrics.weighted_rms_acceleration),
            "rms_relative_displacement_m": float(unit_metrics.rms_relative_displacement),
            "window_start_s": WINDOW_START_S,
            "duration_s": DURATION_S,
        },
        "plate": {"a_v_m_s2": float(plate.metrics().total_value)},
        "batch": {"max_abs_difference": difference},
        "platform_file": {"weighted_rms_acceleration_m_s2": as_data.outputs["platform"].weighted_rms_acceleration_m_s2,
                          "rms_relative_displacement_m": as_data.elements["damper"].rms_relative_displacement_m},
    }


if __name__ == "__main__":
    print(json.dumps(main()))
