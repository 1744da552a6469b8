"""Studies as data: a TOML file a user writes -> one driver -> a finished result.

:func:`load_study` reads a study file into a :class:`StudyDefinition`; :func:`run_study`
runs it on any platform and returns a :class:`StudyResult` (every table's numbers, the
optimum designs' time histories and the convergence histories); the paper's two studies are
packaged files (:data:`PAPER_STUDIES`) that :func:`reproduce` runs. The calibrations of the
default record and of the MR dampers are in :mod:`.calibration_excitation` and
:mod:`.calibration_dampers`.
"""

from .._lazy import lazy_names

# Each name loads its module on first use: reading a study file (``.definition``) loads the
# platform classes and the compiled models only once it is parsed, so a missing file is told fast.
_MODULES = {
    "comparison": ("ComparisonRow", "PlatformComparison", "compare_platforms"),
    "definition": ("DATA_DIR", "PAPER_STUDIES", "ExcitationSource", "StudyDefinition", "load_study",
                   "paper_study_file"),
    "driver": ("default_record", "load_excitation", "optimise_case", "reproduce", "run_study", "with_highpass"),
    "results": ("CaseResult", "PaperView", "StudyResult", "TotalValue", "excitation_summary"),
    "template": ("STUDY_TEMPLATE", "write_template"),
}
__getattr__ = lazy_names(__name__, globals(), _MODULES)

__all__ = [
    "CaseResult", "ComparisonRow", "DATA_DIR", "ExcitationSource", "PAPER_STUDIES", "PaperView",
    "PlatformComparison", "STUDY_TEMPLATE", "StudyDefinition", "StudyResult", "TotalValue", "compare_platforms",
    "default_record", "excitation_summary", "load_excitation", "load_study", "optimise_case", "paper_study_file",
    "reproduce", "run_study", "with_highpass", "write_template",
]
