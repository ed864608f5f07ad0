"""Min/max decimation shared by the static figures and the interactive report (numpy).

A line is cut into bins of consecutive samples; each bin keeps the sample of its minimum and the
sample of its maximum, in the order they occur, so every extremum and the band of a chattering
signal survive while the point count drops to two per bin.
"""

from __future__ import annotations

import numpy as np


def minmax_indices(y: np.ndarray, edges: np.ndarray):
    """(first, second, empty) per bin [edges[k], edges[k+1]): the indices of the bin's minimum
    and maximum in time order (the first occurrence of each), and True where the bin has no
    finite sample. edges: strictly increasing, from 0 to y.size. Non-finite samples are skipped.
    """
    edges = np.asarray(edges, dtype=np.int64)
    starts, lengths = edges[:-1], np.diff(edges)
    missing = ~np.isfinite(y)
    low = np.where(missing, np.inf, y)
    high = np.where(missing, -np.inf, y)
    bin_of = np.repeat(np.arange(starts.size), lengths)
    v_min = np.minimum.reduceat(low, starts)
    v_max = np.maximum.reduceat(high, starts)

    def first_match(values, target):
        idx = np.flatnonzero(values == target[bin_of])  # every bin matches at least once
        bins = bin_of[idx]
        return idx[np.concatenate(([True], bins[1:] != bins[:-1]))]

    i_min, i_max = first_match(low, v_min), first_match(high, v_max)
    return np.minimum(i_min, i_max), np.maximum(i_min, i_max), np.isinf(v_min)
