"""MR dampers from test data: reading characterisation tests, identifying parameter sets.

:func:`load_damper_test` reads a test (imposed motion, command, measured force) into a
:class:`DamperTest`; :func:`platform_suspension.simulation.stroke.damper_force_response`
predicts its force with a parameter set.
"""

from .test_data import DamperTest, derive_velocity, load_damper_test

__all__ = ["DamperTest", "derive_velocity", "load_damper_test"]
