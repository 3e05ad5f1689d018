#!/usr/bin/env python3
"""Cuts whole cycles out of a long dyno recording, as an engineer keeps
a few cycles of a warm-up run for a fit:
    window.py IN.csv OUT.csv FIRST COUNT
FIRST is the first cycle kept (1 = the first), COUNT how many. A cycle
starts at the stroke's lowest point (the velocity is zero there, so a
model started from rest at the window's start meets the damper as it
was); the window's time starts at 0 and every other column is kept as it
is. Fails when the file has fewer whole cycles than asked for."""
import sys

import numpy as np


def main(argv):
    if len(argv) != 5:
        sys.exit(__doc__)
    src, dst, first, count = argv[1], argv[2], int(argv[3]), int(argv[4])
    with open(src) as f:
        header = f.readline().rstrip("\n")
    cols = header.split(",")
    xcol = next(i for i, c in enumerate(cols) if c.split(" [")[0] == "x")
    d = np.loadtxt(src, delimiter=",", skiprows=1, ndmin=2)
    x = d[:, xcol] - np.mean(d[:, xcol])
    # the lowest point between each downward and the next upward crossing
    # of the mean
    up = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0)) + 1
    down = np.flatnonzero((x[:-1] >= 0) & (x[1:] < 0)) + 1
    low = [d + int(np.argmin(x[d:u])) for d, u in
           ((d, up[up > d][0]) for d in down if np.any(up > d))]
    if first < 1 or count < 1 or first + count > len(low):
        sys.exit("window.py: %s has %d whole cycles, cycles %d..%d asked for"
                 % (src, max(len(low) - 1, 0), first, first + count - 1))
    a, b = low[first - 1], low[first - 1 + count]
    w = d[a:b + 1].copy()
    w[:, 0] -= w[0, 0]
    np.savetxt(dst, w, delimiter=",", header=header, comments="", fmt="%.7g")


if __name__ == "__main__":
    main(sys.argv)
