"""MR dampers from test data: reading characterisation tests, identifying parameter sets.

:func:`load_damper_test` reads a test (imposed motion, command, measured force) into a
:class:`DamperTest`; :func:`platform_suspension.simulation.stroke.damper_force_response`
predicts its force with a parameter set; :func:`identify_damper` fits a Bouc-Wen or LuGre
set to measured force and :func:`identified_set_text` writes it as a set file.
:mod:`platform_suspension.study.sizing` sweeps the damper's force size on the study's
platform; the figures are in :mod:`platform_suspension.report.identification`.
"""

from .fit import IdentificationResult, RecordError, identified_set_text, identify_damper
from .test_data import DamperTest, derive_velocity, load_damper_test

__all__ = ["DamperTest", "IdentificationResult", "RecordError", "derive_velocity", "identified_set_text",
           "identify_damper", "load_damper_test"]
