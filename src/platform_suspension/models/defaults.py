"""The damper parameter sets the MR models use when none is named.

This module is the one place that says which set is the default for each damper model, so a
calibration can repoint a default without touching any model code: set a constant to the name
of a set file in ``models/data`` (without ``.toml``) or to a path.
"""

#: Default parameter set of :class:`~platform_suspension.models.MRBoucWen`: Spencer et
#: al.'s SD-1000 set (``spencer_1997_sd1000``, still available by name) with the force-size
#: factor calibrated to the study (``platform-suspension calibrate dampers``).
DEFAULT_BOUC_WEN_SET = "spencer_1997_sd1000_calibrated"

#: Default parameter set of :class:`~platform_suspension.models.MRLuGre`: the assumed
#: RD-1097-01 set (``lord_rd1097_lugre_assumed``, still available by name) with the
#: force-size factor calibrated to the study.
DEFAULT_LUGRE_SET = "lord_rd1097_lugre_calibrated"
