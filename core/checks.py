"""The checks of the control that more than one layer needs, decided in one place.

Each function finds; it neither raises nor warns. The GCP readers turn the findings into warnings (a file
may hold one bad row among many photos), :func:`~resection.core.orient.orient` applies the policy (refuse,
or leave the decision to robust estimation when it has enough GCPs), and the solver refuses what makes the
geometry degenerate (the same point twice).

Pixels follow GDAL's convention (column, row; origin at the top-left corner of the photo).
"""

from functools import lru_cache

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

# Two different ground points closer than this in one photo (pixels): at least one of them is misplaced.
SAME_PIXEL_PX = 2.0
# A pixel this far beyond the frame (pixels) is still inside: normalised coordinates round at the edge.
EDGE_SLACK_PX = 1e-6
# The solver's notion of "the same point": pixels within this (pixels), object points within this fraction
# of the largest coordinate (1 mm at UTM-sized coordinates).
IDENTICAL_PIXEL_PX = 1e-6
IDENTICAL_OBJECT_FRACTION = 1e-9


def pixels_outside(pixel_xy, width, height, slack_px=EDGE_SLACK_PX):
    """(n,) True where a pixel lies outside the ``width`` x ``height`` photo."""
    pixel_xy = np.asarray(pixel_xy, dtype=float).reshape(-1, 2)
    col, row = pixel_xy[:, 0], pixel_xy[:, 1]
    return ~((col >= -slack_px) & (row >= -slack_px) & (col <= width + slack_px) & (row <= height + slack_px))


# Up to this many rows close_pairs compares every pair (a k-d tree's set-up costs more).
_BRUTE_FORCE_UP_TO = 64


@lru_cache(maxsize=256)
def every_pair(n):
    """Index arrays (i, j) of every pair i < j of ``n`` rows, ``np.triu_indices(n, 1)``: kept per n (read-only),
    as each photo's checks and solver ask for them several times."""
    first, second = np.triu_indices(n, k=1)
    first.flags.writeable = second.flags.writeable = False
    return first, second


def close_pairs(values, radius, groups=None):
    """(k, 2) index pairs ``i < j`` of rows of ``values`` within ``radius`` of each other (Euclidean), sorted;
    with ``groups`` (n,) only pairs within one group (e.g. one photo). A k-d tree: linear in n, not quadratic."""
    values = np.array(values, dtype=float)
    if len(values) < 2:
        return np.zeros((0, 2), dtype=int)
    if groups is None and len(values) <= _BRUTE_FORCE_UP_TO:
        # One photo's few GCPs: every pair's distance costs less than building a tree.
        first, second = every_pair(len(values))
        offsets = values[first] - values[second]
        near = np.einsum("ij,ij->i", offsets, offsets) <= radius * radius
        if not near.any():
            return np.zeros((0, 2), dtype=int)
        return np.column_stack([first[near], second[near]])
    if groups is not None:
        # Each group shifted clear of the others along the first axis: the tree finds no pair across groups
        # (thousands of photos share one pixel frame, and would otherwise give millions of pairs to drop).
        low, high = values[:, 0].min(), values[:, 0].max()
        values[:, 0] += codes(groups) * (high - low + 4.0 * radius + 1.0)
    pairs = cKDTree(values).query_pairs(radius, output_type="ndarray")
    if groups is not None and len(pairs):
        groups = np.asarray(groups)
        pairs = pairs[groups[pairs[:, 0]] == groups[pairs[:, 1]]]
    if not len(pairs):
        return np.zeros((0, 2), dtype=int)
    pairs = np.sort(pairs, axis=1)
    return pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]


def linked_groups(pairs, n):
    """Rows linked by ``pairs`` (chains included), as a list of index arrays of two or more rows, in order."""
    pairs = np.asarray(pairs, dtype=int).reshape(-1, 2)
    if not len(pairs):
        return []
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, labels = connected_components(graph, directed=False)
    sizes = np.bincount(labels)
    groups = [np.flatnonzero(labels == label) for label in np.flatnonzero(sizes > 1)]
    return sorted(groups, key=lambda rows: rows[0])


def codes(values):
    """Integer codes (n,) of ``values`` (hashable), numbered by first appearance."""
    index = {value: code for code, value in enumerate(dict.fromkeys(values))}
    return np.fromiter(map(index.__getitem__, values), dtype=np.int64, count=len(values))


def repeated_rows(columns):
    """Groups of rows (lists, in row order, ordered by their first row) whose values agree in every one of
    ``columns`` (each (n,) numbers; NaN equals NaN): found by sorting, so millions of rows cost little."""
    columns = [np.asarray(c, dtype=float) for c in columns]
    n = len(columns[0]) if columns else 0
    if n < 2:
        return []
    keys = [np.where(np.isnan(c), np.inf, c) for c in columns]
    order = np.lexsort(keys[::-1])
    same = np.ones(n - 1, dtype=bool)
    for key in keys:
        ordered = key[order]
        same &= ordered[1:] == ordered[:-1]
    if not same.any():
        return []
    starts = np.flatnonzero(np.diff(np.concatenate([[False], same, [False]]).astype(np.int8)) == 1)
    ends = np.flatnonzero(np.diff(np.concatenate([[False], same, [False]]).astype(np.int8)) == -1)
    groups = [sorted(order[start:end + 1].tolist()) for start, end in zip(starts, ends)]
    return sorted(groups, key=lambda rows: rows[0])


def repeated_ids(ids, groups=None):
    """``{(group, id): [row, ...]}`` for every id that appears more than once within a group (a photo)."""
    ids = list(ids)
    group_codes = np.zeros(len(ids), dtype=np.int64) if groups is None else codes(groups)
    found = {}
    for rows in repeated_rows([group_codes, codes(ids)]):
        found[(None if groups is None else groups[rows[0]], ids[rows[0]])] = rows
    return found


def identical_points(object_xyz, pixel_xy):
    """The solver's coincidences, as lists of index arrays: (same point twice, same ground point at different
    pixels, different ground points on one pixel). Tolerances: :data:`IDENTICAL_PIXEL_PX` and
    :data:`IDENTICAL_OBJECT_FRACTION` of the largest coordinate; pairs are found by distance, so two points a
    hair apart are found wherever they fall (rounding to a grid misses pairs that straddle a cell edge)."""
    object_xyz = np.asarray(object_xyz, dtype=float)
    n = len(object_xyz)
    scale = max(1.0, float(np.max(np.abs(object_xyz)))) if n else 1.0
    same_object = {tuple(p) for p in close_pairs(object_xyz, IDENTICAL_OBJECT_FRACTION * scale).tolist()}
    same_pixel = {tuple(p) for p in close_pairs(pixel_xy, IDENTICAL_PIXEL_PX).tolist()}
    both = same_object & same_pixel
    return (
        linked_groups(sorted(both), n),
        linked_groups(sorted(same_object - both), n),
        linked_groups(sorted(same_pixel - both), n),
    )
