"""Excitation: measured and synthetic cabin-floor vibration records.

A :class:`Record` holds triaxial acceleration [m/s^2] at a uniform sampling rate; its
:meth:`Record.axis` gives the band-limited acceleration, velocity and displacement the
platform models are driven with (:func:`integrate_acceleration`, 0-1 Hz removed as in the
study). Records come from files (:func:`load`: CSV, MATLAB .mat, NumPy .npz/.npy), from
arrays (:func:`from_arrays`), or from the embedded synthetic bucket-wheel excavator cabin
model (:func:`excavator_cabin`, parameters :class:`ExcavatorCabinParameters` read by
:func:`load_cabin_parameters`); :func:`export_csv` writes any record in the loader's format, :func:`record_files` lists a folder's (or a glob pattern's) record files. :func:`default_window` gives a
record's default simulation window, :func:`highpassed_acceleration` the floor acceleration
after the integration's high-pass (the rigid-mount reference) and :func:`record_provenance`
where a record came from (its file's path and SHA-256, sampling rate and units).
:func:`iso7096_record` gives seeded synthetic vertical records of the ISO 7096 seat-test input
classes EM1-EM9 (:func:`iso7096_classes`); :func:`load` takes a class name, ``"EM6"``, for its
default record.
"""

from .columns import UnitsWarning
from .integration import EDGE_S, IntegratedMotion, integrate_acceleration, removal_note
from .iso7096 import (
    Iso7096Class,
    is_iso7096_class_name,
    iso7096_class,
    iso7096_classes,
    iso7096_named_record,
    iso7096_record,
    iso7096_target_psd,
)
from .loaders import STANDARD_GRAVITY, export_csv, load, parse_columns, record_files
from .record import (AXES, STUDY_WINDOW_S, AxisMotion, Record, default_window, from_arrays, highpassed_acceleration,
                     record_provenance)
from .synthetic import (
    DEFAULT_SEED,
    CabinAxisParameters,
    ExcavatorCabinParameters,
    excavator_cabin,
    load_cabin_parameters,
)

__all__ = [
    "AXES",
    "AxisMotion",
    "CabinAxisParameters",
    "DEFAULT_SEED",
    "EDGE_S",
    "ExcavatorCabinParameters",
    "IntegratedMotion",
    "Iso7096Class",
    "Record",
    "STANDARD_GRAVITY",
    "STUDY_WINDOW_S",
    "UnitsWarning",
    "default_window",
    "excavator_cabin",
    "export_csv",
    "from_arrays",
    "highpassed_acceleration",
    "integrate_acceleration",
    "removal_note",
    "is_iso7096_class_name",
    "iso7096_class",
    "iso7096_classes",
    "iso7096_named_record",
    "iso7096_record",
    "iso7096_target_psd",
    "load",
    "load_cabin_parameters",
    "parse_columns",
    "record_files",
    "record_provenance",
]
