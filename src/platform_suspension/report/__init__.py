"""Reports of finished results: printed tables, JSON and CSV files, figures.

``tables`` prints and formats, ``files`` writes, ``figures`` draws, ``progress`` shows long
runs; none of them runs a simulation: they read :class:`~platform_suspension.study.StudyResult`.
"""

from .files import write_json, write_outputs
from .progress import ProgressBars
from .tables import comparison_table, platform_tables, print_report, table_csv

__all__ = ["ProgressBars", "comparison_table", "platform_tables", "print_report", "table_csv", "write_json",
           "write_outputs"]
