"""Reports: one self-contained HTML page per game, ``egta reproduce`` run or exploration (``egta report``).

Modules:

- ``page``      the page: sections, tables, embedded images, the inline style and table-sorting script;
- ``svg``       inline SVG figures (line charts, heatmaps, graphs), colour-blind-safe;
- ``markdown``  the Markdown egtakit's runs write, as HTML;
- ``game``      a game file's report (size, cost heatmaps, the default solvers' answers, response graph);
- ``study``     an ``egta reproduce`` folder's report, and an exploration run's;
- ``build``     :func:`write_report`: which report a path gets.
"""

from typing import TYPE_CHECKING

from egta_core._lazy import lazy_exports

_EXPORTS = {"report_page": "egta_core.reporting.build", "write_report": "egta_core.reporting.build"}
__all__ = ["report_page", "write_report"]
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

if TYPE_CHECKING:
    from egta_core.reporting.build import report_page, write_report
