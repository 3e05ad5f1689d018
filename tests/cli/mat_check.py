"""A damperlab .mat file against the CSV of the same run (tests/cli/test_formats.sh).

usage: mat_check.py OUT.mat OUT.csv MODEL VERSION [complete|partial]

Loads OUT.mat with scipy.io.loadmat as a user would, and checks, printing
one line per failed check and exiting 1 if any:
- every column of the CSV is a double column vector (n x 1) named as
  docs/cli.md says (dyno.F -> dyno_F), in the CSV's order;
- its values are the CSV's: the time exactly (the CSV writes it in its
  shortest exact form), the others the same doubles printed with %.10g
  (the CSV's format), text for text;
- names, units and variables (cell arrays) are the CSV header's paths and
  units and the variable names;
- the struct damperlab: model, version, created (ISO 8601 UTC), samples,
  t_start, partial and note as the CSV marks it (its last comment line).

With "partial" and a CSV of another run (an interrupted run does not stop
twice at the same point), only the .mat's own consistency and its note are
checked; the CSV is then only read for its header.
"""
import csv
import re
import sys

import numpy as np
import scipy.io

KEYWORDS = {"break", "case", "catch", "classdef", "continue", "else", "elseif",
            "end", "for", "function", "global", "if", "otherwise", "parfor",
            "persistent", "return", "spmd", "switch", "try", "while"}

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL: " + what)


def matlab_name(path):
    """The rule of docs/cli.md, written again from its text."""
    s = re.sub(r"[^A-Za-z0-9_]", "_", path)
    if not re.match(r"[A-Za-z]", path) or path in KEYWORDS:
        s = "x" + s
    return s[:63]


def unique(names):
    seen = {"names", "units", "variables", "damperlab"}
    out = []
    for n in names:
        c, k = n, 2
        while c in seen:
            suf = "_%d" % k
            c = n[:63 - len(suf)] + suf
            k += 1
        seen.add(c)
        out.append(c)
    return out


def text(v):
    """A MATLAB char array as loaded by scipy (squeeze_me): a str, or an
    empty array for ''."""
    if isinstance(v, str):
        return v
    v = np.asarray(v)
    return "" if v.size == 0 else str(v.item())


def main():
    mat_path, csv_path, model, version = sys.argv[1:5]
    mode = sys.argv[5] if len(sys.argv) > 5 else "complete"
    with open(csv_path, newline="") as f:
        lines = f.read().splitlines()
    comments = [l for l in lines if l.startswith("#")]
    rows = list(csv.reader(l for l in lines if not l.startswith("#")))
    header, data = rows[0], rows[1:]
    paths, units = [], []
    for h in header:
        m = re.fullmatch(r"(.*\S) \[(.*)\]", h)
        paths.append(m.group(1) if m else h)
        units.append(m.group(2) if m else "")
    variables = unique([matlab_name(p) for p in paths])

    raw = scipy.io.loadmat(mat_path)
    d = scipy.io.loadmat(mat_path, squeeze_me=True)
    check(raw["__header__"].startswith(b"MATLAB 5.0 MAT-file, Created by: damperlab "),
          "header text: %r" % raw["__header__"])
    order = [k for k in raw if not k.startswith("__")]
    check(order == variables + ["names", "units", "variables", "damperlab"],
          "variables in the file: %s" % order)
    check([text(x) for x in d["names"]] == paths, "names: %s" % d["names"])
    check([text(x) for x in d["units"]] == units, "units: %s" % d["units"])
    check([text(x) for x in d["variables"]] == variables,
          "variables: %s" % d["variables"])
    n = raw["time"].shape[0]
    for v in variables:
        a = raw[v]
        check(a.dtype == np.float64 and a.shape == (n, 1),
              "%s: a double column vector of %d, is %s %s" % (v, n, a.dtype, a.shape))

    meta = scipy.io.loadmat(mat_path, squeeze_me=True, simplify_cells=True)["damperlab"]
    check(text(meta["model"]) == model, "damperlab.model: %r" % meta["model"])
    check(text(meta["version"]) == version, "damperlab.version: %r" % meta["version"])
    check(re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", text(meta["created"])) is not None,
          "damperlab.created: %r" % meta["created"])
    check(meta["samples"] == n, "damperlab.samples %r, %d rows" % (meta["samples"], n))
    check(meta["t_start"] == raw["time"][0, 0] if n else True, "damperlab.t_start")
    check(raw["damperlab"]["partial"][0, 0].dtype == np.uint8, "partial is a logical")
    partial = bool(meta["partial"])
    note = text(meta["note"])
    if mode == "complete":
        check(not partial and note == "", "complete: partial %r, note %r" % (partial, note))
    else:
        check(partial, "partial: damperlab.partial is false")
        check(note.startswith("partial: "), "partial: note %r" % note)
        m = re.search(r"; (\d+) samples up to t = ([^ ]+) s of t_end = ([^ ]+) s", note)
        check(m is not None and int(m.group(1)) == n and
              float(m.group(3)) == meta["t_end"],
              "partial: the note's counts %r (%d rows)" % (note, n))
        if m and n:
            check(raw["time"][-1, 0] <= float(m.group(2)), "partial: last time")
    if mode == "partial-other":  # the CSV is of another run
        finish()
        return

    check(len(data) == n, "rows: CSV %d, .mat %d" % (len(data), n))
    if comments:
        check(note == comments[-1][2:], "note %r vs the CSV's %r" % (note, comments[-1]))
    bad = 0
    for i, row in enumerate(data[:n]):
        for j, v in enumerate(variables):
            x = raw[v][i, 0]
            if j == 0:
                ok = float(row[0]) == x
            else:
                ok = "%.10g" % (x + 0.0) == row[j]  # -0 is written 0
            if not ok and bad < 5:
                print("FAIL: row %d, %s: .mat %r, CSV %s" % (i + 1, v, x, row[j]))
            bad += not ok
    check(bad == 0, "%d values differ from the CSV" % bad)
    finish()


def finish():
    print("mat_check: %s" % ("ok" if not failures else "%d failed" % len(failures)))
    sys.exit(1 if failures else 0)


main()
