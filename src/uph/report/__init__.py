"""Report layer: the paper's figures (:mod:`uph.report.figures`) and the self-contained
HTML report (:mod:`uph.report.html`)."""

from uph.report.figures import FIGURES, FigureSpec, figure_filename, figure_spec, make_figures

__all__ = ["FIGURES", "FigureSpec", "figure_filename", "figure_spec", "make_figures"]
