"""Report layer: the paper's Figures 5-11 (:mod:`uph.report.figures`) and the
self-contained HTML report (:mod:`uph.report.html`).

>>> from uph.report import FIGURES, figure_filename
>>> figure_filename(FIGURES[0].stem, "paper")
'fig05-rudder-paper.png'
"""

from uph.report.figures import FIGURES, FigureSpec, figure_filename, figure_spec, make_figures
from uph.report.html import PAPER_TABLE5, build_report, render_report

__all__ = ["FIGURES", "PAPER_TABLE5", "FigureSpec", "build_report", "figure_filename",
           "figure_spec", "make_figures", "render_report"]
