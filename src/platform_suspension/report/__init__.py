"""Reports of finished results: printed tables, JSON and CSV files, figures.

``tables`` prints and formats, ``files`` writes, ``figures`` draws; none of them runs a
simulation.
"""

from .tables import print_report, table_csv, write_json, write_outputs

__all__ = ["print_report", "table_csv", "write_json", "write_outputs"]
