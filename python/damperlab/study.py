"""The dyno program of `damper sweep` from Python, one run per task.

    rows = damperlab.sweep("models/monotube.yaml", [0.05, 0.15, 0.3],
                           over=("bleed.clicks", [0, 20]))

Each run is a function of its arguments alone (dyno_run), so any map
spreads the runs: the builtin map (serial), a thread or process pool, or
a Dask cluster (client=...: client.map, then client.gather), the workers
each reading a model once and keeping it for their later runs. The run is
the sweep's (docs/sweep.md): the stroke input a sine of amplitude `stroke`
at f = v / (2 pi stroke), `cycles` cycles sampled every T / 400, the last
cycle's peak forces and forces at peak velocity, at the tolerances of
`resolution`, so that the numbers are those of sweep.csv (its raw
columns; the gas force and the pressures are the command's).
"""

import math
import threading

import numpy as np

from . import Error, Model

__all__ = ["dyno_run", "sweep"]

# the sweep's solver tolerance per resolution (analysis/dm_accuracy.c)
_SAFETY = 10.0
_local = threading.local()


def _tolerance(resolution):
    r = resolution / _SAFETY
    return min(max(r, 1e-9), 1e-3) if r > 0 and math.isfinite(r) else 1e-6


def _model(path, sets):
    """This thread's copy of the model with these overrides, read once."""
    cache = getattr(_local, "models", None)
    if cache is None:
        cache = _local.models = {}
    key = (path, tuple(sets))
    if key not in cache:
        cache[key] = Model(path, set=dict(sets))
    return cache[key]


def _sets(set, over, resolution):
    sets = list((set or {}).items())
    if not any(k in ("solver.rtol", "solver.atol") for k, _ in sets):
        tol = "%.3g" % _tolerance(resolution)
        sets += [("solver.rtol", tol), ("solver.atol", tol)]
    if over is not None:
        sets.append(over)
    return sets


def dyno_run(model, v, stroke=0.025, cycles=3, set=None, over=None,
             drive="dyno.x", force="dyno.F", resolution=1e-3):
    """One run of the dyno program at peak velocity v [m/s]: a dict with
    the sweep's raw columns (F_rebound, F_compression, F_vpeak_rebound,
    F_vpeak_compression, v_peak_rebound, v_peak_compression [SI], steps,
    ok; message when the run failed). over: (parameter, value) set when
    the model is read, as `--over`; set: overrides, as `--set`."""
    row = {"over": over[1] if over else None, "v": v, "stroke": stroke}
    try:
        m = _model(model, _sets(set, over, resolution))
        f = v / (2.0 * math.pi * stroke)
        period = 1.0 / f
        comp = drive[:drive.rindex(".")]
        m.drive_sine(drive, stroke, f)
        r = m.run(t_end=cycles * period, dt=period / 400,
                  outputs=[comp + ".a.v", force])
    except Error as e:
        row.update(ok=0, steps=0, message=e.message)
        return row
    last = r.time >= (cycles - 1) * period * (1.0 - 1e-9)
    vel, F = r[comp + ".a.v"][last], r[force][last]
    hi, lo = int(np.argmax(vel)), int(np.argmin(vel))
    row.update(ok=1, steps=r.stats["steps"], F_rebound=float(F.max()),
               F_compression=float(F.min()), F_vpeak_rebound=float(F[hi]),
               F_vpeak_compression=float(F[lo]),
               v_peak_rebound=float(vel[hi]),
               v_peak_compression=float(vel[lo]))
    return row


def _task(args):
    model, v, kw = args
    return dyno_run(model, v, **kw)


def sweep(model, velocities, over=None, client=None, map=map, **kw):
    """Every velocity for every value of over = (parameter, [values]) (or
    None), in the order of `damper sweep` (the values outer): a list of
    dyno_run's dicts. The runs go through map(fn, tasks), or a Dask
    client's map and gather."""
    values = [(over[0], x) for x in over[1]] if over else [None]
    tasks = [(str(model), float(v), dict(kw, over=o))
             for o in values for v in velocities]
    if client is not None:
        return client.gather(client.map(_task, tasks, pure=False))
    return list(map(_task, tasks))
