"""The element scheme's imposed-motion path (a damper test): `stroke_response` is that path for
one damper at a held command, `damper_force_response` for a command history, and the path
converges as its sub-steps shrink."""

import numpy as np
import pytest

from platform_suspension.models import MRBoucWen, MRLuGre
from platform_suspension.simulation import stroke_response
from platform_suspension.simulation.stroke import damper_force_response
from platform_suspension.simulation.structure import Element, Output, Structure
from platform_suspension.simulation.structure_run import imposed_motion_run


def _imposed_force(values, r, rd, fs, substeps):
    """Force of one damper element whose deflection follows (r, r') at the samples."""
    row = {"stroke": 1.0, "x": -1.0}
    s = Structure("damper test", ("stroke",), [[1.0]], ("x",), (Element("damper", "damper", row, values),),
                  (Output("rod", {"stroke": 1.0}, "x"),))
    force, internal, command = imposed_motion_run(s, r[np.newaxis], rd[np.newaxis], fs, substeps)
    assert force.shape == internal.shape == command.shape == (1, r.size)
    np.testing.assert_array_equal(command[0], values["command"])
    return force[0]


@pytest.mark.parametrize("model, damper, values", [
    ("bouc-wen", MRBoucWen(4000.0, 2.25, parameter_set="spencer_1997_sd1000"),
     {"model": "mr-bouc-wen", "command": 2.25, "parameter_set": "spencer_1997_sd1000"}),
    ("lugre", MRLuGre(3000.0, 2.0, parameter_set="lord_rd1097_lugre_assumed"),
     {"model": "mr-lugre", "command": 2.0, "parameter_set": "lord_rd1097_lugre_assumed"}),
])
def test_a_sinusoidal_stroke_gives_the_stroke_response_and_converges(model, damper, values):
    # Spencer et al.'s test: 1.5 cm at 2.5 Hz, two cycles at 2000 samples/s.
    fs, substeps = 2000.0, 4
    t = np.arange(int(2 * fs / 2.5)) / fs
    w = 2 * np.pi * 2.5
    r, rd = 0.015 * np.sin(w * t), 0.015 * w * np.cos(w * t)
    ours = _imposed_force(values, r, rd, fs, substeps)
    np.testing.assert_array_equal(ours, stroke_response(damper, r, rd, fs, substeps=substeps).force)
    # The command as a held history: the same force, to the bit.
    held = damper_force_response(damper, r, rd, damper.command, fs, eta=0.0, substeps=substeps).force
    np.testing.assert_array_equal(held, ours)
    # Twenty times the rate: the same force within 1 % of its spread (the motion linear between
    # the samples either way, so the difference is the integration's alone).
    fine = damper_force_response(damper, r, rd, damper.command, fs, eta=0.0, substeps=80).force
    assert np.sqrt(np.mean((ours - fine) ** 2)) < 0.01 * np.std(fine)
