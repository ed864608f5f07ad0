"""Colours, line styles and matplotlib settings shared by every quadsmc figure.

One controller keeps one colour and one line style in every figure of a run. The three laws of
the paper have fixed styles; further controllers (user-named variants) take the next entries of
EXTRA_STYLES in the order they appear in metrics.json. The palette is Okabe-Ito (colour-blind
safe) and every style also differs in dash pattern, so figures survive greyscale printing.
"""

from __future__ import annotations

from dataclasses import dataclass

# Journal widths [in]: one column and two columns.
COLUMN_WIDTH_IN = 3.5
PAGE_WIDTH_IN = 7.0
# PNG resolution [dots per inch]; a 7 in figure is 1400 px wide.
PNG_DPI = 200
FONT_SIZE_PT = 7.5
LINE_WIDTH_PT = 0.9

REFERENCE_COLOR = "#000000"
ONSET_COLOR = "#7f7f7f"


@dataclass(frozen=True)
class LineStyle:
    color: str
    dashes: tuple  # matplotlib dash pattern (on, off, ...) in points; () is solid
    marker: str  # used where lines are not drawn (bar hatching, legend of divergence)

    def kwargs(self) -> dict:
        """Keyword arguments for Axes.plot."""
        if self.dashes:
            return {"color": self.color, "dashes": self.dashes}
        return {"color": self.color, "linestyle": "-"}


# Fixed styles of the paper's three laws (the proposed ASOSMC solid, drawn last) and of the
# baselines.
LAW_STYLES = {
    "csmc": LineStyle("#D55E00", (4.0, 1.5), "s"),  # vermillion, dashed
    "sosmc": LineStyle("#0072B2", (6.0, 1.5, 1.5, 1.5), "^"),  # blue, dash-dot
    "asosmc": LineStyle("#009E73", (), "o"),  # bluish green, solid
    # The baselines of docs/baselines.md.
    "csmc-bl": LineStyle("#CC79A7", (1.5, 1.0), "D"),  # reddish purple, dotted
    "ntsmc": LineStyle("#E69F00", (8.0, 2.0), "v"),  # orange, long dash
    "pid": LineStyle("#56B4E9", (3.0, 1.0, 1.0, 1.0, 1.0, 1.0), "P"),  # sky blue, dash-dot-dot
    "se3": LineStyle("#882255", (5.0, 1.0, 1.0, 1.0), "X"),  # wine, dash-dot
}
EXTRA_STYLES = (
    LineStyle("#F0E442", (2.0, 2.0), "*"),  # yellow, short dash
    LineStyle("#000000", (2.0, 2.0), "h"),  # black, short dash
    LineStyle("#999933", (6.0, 1.0, 1.0, 1.0, 1.0, 1.0), "p"),  # olive, dash-dot-dot
    LineStyle("#332288", (4.0, 1.0), "d"),  # indigo, dashed
)
REFERENCE_STYLE = {"color": REFERENCE_COLOR, "dashes": (1.0, 1.2), "linewidth": 1.1}


def assign_styles(runs) -> dict:
    """Maps each controller name to its LineStyle.

    runs: sequence of (controller name, law name) in metrics.json order. A controller named
    after a law (or, failing that, the first controller of that law) gets the law's fixed
    style; every other controller gets the next extra style, cycling when they run out.
    """
    styles = {}
    taken_laws = set()
    # First pass: controllers whose name is a law name own that law's style.
    for name, law in runs:
        if name in LAW_STYLES and law == name and name not in taken_laws:
            styles[name] = LAW_STYLES[name]
            taken_laws.add(name)
    # Second pass: the first other controller of a law whose style is still free.
    for name, law in runs:
        if name not in styles and law in LAW_STYLES and law not in taken_laws:
            styles[name] = LAW_STYLES[law]
            taken_laws.add(law)
    extra = 0
    for name, _ in runs:
        if name not in styles:
            styles[name] = EXTRA_STYLES[extra % len(EXTRA_STYLES)]
            extra += 1
    return styles


def rc_params() -> dict:
    """matplotlib settings for deterministic, journal-ready output."""
    return {
        "font.family": "DejaVu Sans",
        "font.size": FONT_SIZE_PT,
        "axes.titlesize": FONT_SIZE_PT,
        "axes.labelsize": FONT_SIZE_PT,
        "xtick.labelsize": FONT_SIZE_PT - 0.5,
        "ytick.labelsize": FONT_SIZE_PT - 0.5,
        "legend.fontsize": FONT_SIZE_PT - 0.5,
        "legend.frameon": False,
        "lines.linewidth": LINE_WIDTH_PT,
        "axes.linewidth": 0.6,
        "axes.grid": True,
        "grid.linewidth": 0.4,
        "grid.alpha": 0.5,
        "axes.formatter.useoffset": False,
        "axes.formatter.limits": (-3, 4),
        "mathtext.fontset": "dejavusans",
        # Journals require TrueType (Type 42) fonts, never Type 3.
        "pdf.fonttype": 42,
        "ps.fonttype": 42,
        "pdf.compression": 6,
        # Text as paths in SVG; ids hashed with a fixed salt, so two renders are identical.
        "svg.fonttype": "path",
        "svg.hashsalt": "quadsmc",
        "path.simplify": True,
        "savefig.dpi": PNG_DPI,
        "figure.dpi": 100,
        "agg.path.chunksize": 0,
    }
