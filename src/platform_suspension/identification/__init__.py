"""MR dampers from test data: reading characterisation tests, identifying parameter sets.

:func:`load_damper_test` reads a test (imposed motion, command, measured force) into a
:class:`DamperTest`; :func:`predict_test_force` predicts its force with a parameter set
over a window (:func:`platform_suspension.simulation.stroke.damper_force_response`), with its
errors beside those without the spans where the record is clipped (:func:`saturated_spans`);
:func:`identify_damper` fits a Bouc-Wen or LuGre set to measured force and
:func:`identified_set_text` writes it as a set file.
:mod:`platform_suspension.study.sizing` sweeps the damper's force size on the study's
platform; the figures are in :mod:`platform_suspension.report.identification`.
"""

from .._lazy import lazy_names

# Each name loads its module on first use: reading a test file (``.test_data``) does not load the
# compiled models the fit and the prediction run on, so a missing file is told fast.
_MODULES = {
    "fit": ("IdentificationResult", "RecordError", "identified_set_text", "identify_damper"),
    "prediction": ("ForceError", "ForcePrediction", "force_error", "predict_test_force"),
    "saturation": ("SaturatedSpan", "flat_runs_at_extremes", "outside_spans", "saturated_spans"),
    "test_data": ("DamperTest", "derive_velocity", "load_damper_test"),
}
__getattr__ = lazy_names(__name__, globals(), _MODULES)

__all__ = ["DamperTest", "ForceError", "ForcePrediction", "IdentificationResult", "RecordError", "SaturatedSpan",
           "derive_velocity", "flat_runs_at_extremes", "force_error", "identified_set_text", "identify_damper",
           "load_damper_test", "outside_spans", "predict_test_force", "saturated_spans"]
