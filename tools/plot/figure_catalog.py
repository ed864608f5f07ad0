"""Names, sizes and captions of the figures (standard library only, used by the report too)."""

from __future__ import annotations

from dataclasses import dataclass

import plot_style


@dataclass(frozen=True)
class FigureEntry:
    name: str  # file name without extension
    size_in: tuple  # (width, height) [in]; widths are journal column or page widths
    caption: str


_C, _P = plot_style.COLUMN_WIDTH_IN, plot_style.PAGE_WIDTH_IN

CATALOG = (
    FigureEntry("fig3_trajectory_3d", (_C, 3.6),
                "Reference and flown paths in 3-D (paper Fig. 3); dots mark the start."),
    FigureEntry("fig4_states", (_P, 6.2),
                "Position and attitude against time with the reference (paper Fig. 4). The "
                "attitude reference is each controller's desired angle (thin dotted lines in "
                "the controller's colour)."),
    FigureEntry("fig5_attitude_errors", (_C, 5.0),
                "Attitude errors, actual minus desired (paper Fig. 5)."),
    FigureEntry("fig6_inputs", (_P, 6.6),
                "Control inputs u1..u4 (paper Fig. 6), with the zoomed window (shaded on the "
                "left) where chattering can be seen."),
    FigureEntry("sliding_variables", (_P, 6.2),
                "Sliding variables s = c e + e' of the six channels."),
    FigureEntry("asosmc_mu", (_P, 7.0),
                "Adaptive gains mu1 and mu2 of the runs with law asosmc, per channel (docs/model.md §7)."),
    FigureEntry("input_spectra", (_P, 2.8),
                "Power spectral density of the attitude inputs u2..u4 (Welch, Hann window, "
                "whole run, mean removed); chattering appears as power above the cutoff."),
    FigureEntry("metrics_chart", (_P, 4.5),
                "RMSE per axis before and after the disturbance onset (the whole run when there "
                "is no disturbance), per controller, on a logarithmic scale."),
)

NAMES = tuple(e.name for e in CATALOG)
