"""Blobs, compiled: samples of the object colours connected across neighbouring scan lines.

The samples of any wanted class are connected 8-ways in the (line, sample) grid of the scan
(so a beacon's two colours are one component), then each component is split by class: a
blob is the samples of one class in one component. Components are numbered by the first
2 x 2 block of the grid they touch, blocks in row-major order (the numbering of OpenCV's
block-based labelling, which earlier versions used): it decides between blobs of equal area.
"""

from __future__ import annotations

import numpy as np

from perception.jit import kernel


@kernel
def blob_table(classes: np.ndarray, wanted: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Blobs of the classes with ``wanted[class]`` in ``classes`` (L, S), ordered by class,
    then largest first, then component number: rows ``class, area, end`` (B, 3), and rows
    ``line, first, last`` (R, 3) of each blob's extent on the scan lines it covers (lines
    ascending, first and last sample inclusive): blob ``b`` has rows ``end[b - 1]`` (0 for
    the first) to ``end[b] - 1``. Two arrays: each array a kernel returns costs a
    microsecond."""
    run_line, run_start, run_end = _runs(classes, wanted)
    component = _components(run_line, run_start, run_end, classes.shape[1])
    slot = np.full(256, -1, np.intp)  # the wanted classes numbered 0, 1, ...
    kinds = 0
    for c in range(256):
        if wanted[c]:
            slot[c] = kinds
            kinds += 1
    # every wanted sample, in scan order, with its blob (component and class)
    total = 0
    for r in range(run_line.size):
        total += run_end[r] - run_start[r]
    blob_of = np.full((component.max() + 1 if component.size else 0) * kinds, -1, np.intp)
    blob = np.empty(total, np.intp)
    sample_line = np.empty(total, np.intp)
    sample = np.empty(total, np.intp)
    blob_class = np.empty(total, np.intp)
    blob_component = np.empty(total, np.intp)
    n_blobs = k = 0
    for r in range(run_line.size):
        li = run_line[r]
        for s in range(run_start[r], run_end[r]):
            c = classes[li, s]
            key = component[r] * kinds + slot[c]
            if blob_of[key] < 0:
                blob_of[key] = n_blobs
                blob_class[n_blobs], blob_component[n_blobs] = c, component[r]
                n_blobs += 1
            blob[k], sample_line[k], sample[k] = blob_of[key], li, s
            k += 1
    area = np.zeros(n_blobs, np.intp)
    for k in range(total):
        area[blob[k]] += 1
    # the blobs' order, then their samples grouped by blob (in scan order within each)
    rank_key = np.empty(n_blobs, np.int64)
    for b in range(n_blobs):
        rank_key[b] = (blob_class[b] * (total + 1) + total - area[b]) * (n_blobs + 1)
        rank_key[b] += blob_component[b]
    order = np.argsort(rank_key)
    rank = np.empty(n_blobs, np.intp)
    offset = np.empty(n_blobs + 1, np.intp)
    offset[0] = 0
    for i in range(n_blobs):
        rank[order[i]] = i
        offset[i + 1] = offset[i] + area[order[i]]
    fill = offset[:-1].copy()
    grouped = np.empty(total, np.intp)
    for k in range(total):
        b = rank[blob[k]]
        grouped[fill[b]] = k
        fill[b] += 1
    # each blob's first and last sample per scan line
    blobs = np.empty((n_blobs, 3), np.intp)
    extents = np.empty((total, 3), np.intp)
    n = 0
    for b in range(n_blobs):
        for i in range(offset[b], offset[b + 1]):
            k = grouped[i]
            if i == offset[b] or sample_line[k] != extents[n - 1, 0]:
                extents[n, 0], extents[n, 1] = sample_line[k], sample[k]
                n += 1
            extents[n - 1, 2] = sample[k]
        blobs[b, 0], blobs[b, 1], blobs[b, 2] = blob_class[order[b]], area[order[b]], n
    return blobs, extents[:n]


@kernel
def _runs(classes: np.ndarray, wanted: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Runs of wanted samples along each scan line: line, first sample, end (exclusive)."""
    n_lines, n = classes.shape
    size = n_lines * ((n + 1) // 2)
    line = np.empty(size, np.intp)
    start = np.empty(size, np.intp)
    end = np.empty(size, np.intp)
    runs = 0
    for li in range(n_lines):
        s = 0
        while s < n:
            if not wanted[classes[li, s]]:
                s += 1
                continue
            line[runs], start[runs] = li, s
            while s < n and wanted[classes[li, s]]:
                s += 1
            end[runs] = s
            runs += 1
    return line[:runs], start[:runs], end[:runs]


@kernel
def _components(line: np.ndarray, start: np.ndarray, end: np.ndarray, n: int) -> np.ndarray:
    """The component number of each run (runs on neighbouring lines that touch, diagonally
    too, are connected), numbered by each component's first 2 x 2 block of the grid."""
    runs = line.size
    parent = np.arange(runs)
    a = 0  # first run on the previous line
    b = 0  # first run on this line
    while b < runs:
        c = b  # one past the last run on this line
        while c < runs and line[c] == line[b]:
            c += 1
        if a < b and line[a] == line[b] - 1:
            i, j = a, b
            while i < b and j < c:
                if start[i] <= end[j] and start[j] <= end[i]:
                    _union(parent, i, j)
                if end[i] < end[j]:
                    i += 1
                else:
                    j += 1
        a, b = b, c
    blocks_per_row = (n + 1) // 2
    first_block = np.full(runs, np.iinfo(np.int64).max, np.int64)  # of each component's root
    for r in range(runs):
        root = _find(parent, r)
        block = (line[r] // 2) * blocks_per_row + start[r] // 2
        first_block[root] = min(first_block[root], block)
    # number the components in the order of their first blocks (one root per block)
    root_of = np.full((line[-1] // 2 + 1) * blocks_per_row if runs else 0, -1, np.intp)
    for r in range(runs):
        if parent[r] == r:
            root_of[first_block[r]] = r
    number = np.empty(runs, np.intp)
    roots = 0
    for block in range(root_of.size):
        if root_of[block] >= 0:
            number[root_of[block]] = roots
            roots += 1
    out = np.empty(runs, np.intp)
    for r in range(runs):
        out[r] = number[_find(parent, r)]
    return out


@kernel
def _find(parent: np.ndarray, i: int) -> int:
    while parent[i] != i:
        parent[i] = parent[parent[i]]
        i = parent[i]
    return i


@kernel
def _union(parent: np.ndarray, i: int, j: int) -> None:
    ri, rj = _find(parent, i), _find(parent, j)
    if ri != rj:
        parent[max(ri, rj)] = min(ri, rj)
