"""How natmotion draws a figure: object-oriented matplotlib, a matplotlib.figure.Figure on its own
Agg canvas. No pyplot and no matplotlib.use(): the caller's backend and pyplot state stay as they
are, and nothing needs a display. One resolution (DPI) and one save() for every PNG.

The figures themselves: natmotion.studies.plots (the studies, the paper's Figs. 1-6) and
natmotion.trials.plots (the trials, Figs. 9 and 10, and the sensitivity map). matplotlib (the
``plots`` extra) is imported only when a figure is drawn; without it, new_figure() raises
ModuleNotFoundError naming the extra to install.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Tuple, Union

from ._cli_common import extra_providing

#: Resolution of every PNG [dots per inch]; sizes are in inches, fonts in points.
DPI = 110

PathLike = Union[str, "os.PathLike[str]"]


def _require_matplotlib() -> None:
    try:
        import matplotlib  # noqa: F401
    except ModuleNotFoundError as error:
        if error.name != "matplotlib":
            raise
        extra = extra_providing("matplotlib")
        raise ModuleNotFoundError(
            f"natmotion's figures need matplotlib, from the '{extra}' extra: "
            f"pip install 'natmotion[{extra}]' (or write no figures)",
            name="matplotlib",
        ) from None


def new_figure(width: float, height: float) -> Any:
    """An empty Figure of width x height [in] at DPI, attached to an Agg canvas."""
    _require_matplotlib()
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(figsize=(width, height), dpi=DPI)
    FigureCanvasAgg(figure)
    return figure


def subplots(width: float, height: float, rows: int = 1, columns: int = 1, **options: Any) -> Tuple[Any, Any]:
    """(figure, axes) as pyplot.subplots makes them (``options``: sharex, sharey, ...), on new_figure()."""
    figure = new_figure(width, height)
    return figure, figure.subplots(rows, columns, **options)


def save(figure: Any, path: PathLike, tight_layout: bool = True) -> Path:
    """Write ``figure`` as a PNG at DPI to ``path`` (str or os.PathLike), after tight_layout() unless
    told not to (a figure that places its own axes); returns the path as a Path."""
    if tight_layout:
        figure.tight_layout()
    path = Path(path)
    figure.savefig(path, dpi=DPI)
    return path
