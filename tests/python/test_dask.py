"""The dyno program from Python (damperlab.sweep), serial and on a Dask
cluster of two worker processes: the same numbers, bit for bit, both
workers at work, a failed run carried back with its message; and the
numbers of `damper sweep` for the same study (its sweep.csv holds 10
significant digits of the same doubles)."""

import csv
import os
import subprocess

import numpy as np
from distributed import Client, LocalCluster, get_task_stream

import damperlab

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
MONO = os.path.join(ROOT, "models", "monotube.yaml")
DAMPER = os.environ.get("DAMPERLAB_DAMPER", "damper")
VELS = [0.05, 0.15, 0.3]
# clicks = 50 is beyond the needle's travel (n_max = 40): runs 4-6 fail
OVER = ("bleed.clicks", [0, 50])
COLS = ["F_rebound", "F_compression", "F_vpeak_rebound",
        "F_vpeak_compression", "v_peak_rebound", "v_peak_compression"]


def test_dask_cluster_as_serial_and_as_damper_sweep(tmp_path):
    serial = damperlab.sweep(MONO, VELS, over=OVER)
    assert [r["ok"] for r in serial] == [1, 1, 1, 0, 0, 0]
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, \
            Client(cluster) as client:
        client.wait_for_workers(2)
        with get_task_stream(client) as ts:
            dist = damperlab.sweep(MONO, VELS, over=OVER, client=client)
        workers = {t["worker"] for t in ts.data}
    assert len(workers) == 2, workers
    # every number as the serial run's, exactly (the same doubles)
    assert dist == serial
    assert "clicks = 50 is beyond the needle travel n_max = 40" in \
        dist[3]["message"]

    out = tmp_path / "sweep"
    p = subprocess.run([DAMPER, "sweep", MONO, "--velocities",
                        ",".join("%g" % v for v in VELS) + " m/s",
                        "--over", "bleed.clicks=0,50", "-j", "1", "-o",
                        str(out)], capture_output=True, text=True)
    assert p.returncode == 4, p.stderr
    with open(out / "sweep.csv") as f:
        rows = list(csv.DictReader(r for r in f if not r.startswith("#")))
    assert len(rows) == len(dist)
    for cli, py in zip(rows, dist):
        assert int(cli["ok"]) == py["ok"]
        assert float(cli["v [m/s]"]) == py["v"]
        if not py["ok"]:
            continue
        assert int(cli["steps"]) == py["steps"]
        for c in COLS:
            unit = "m/s" if c.startswith("v_") else "N"
            x = float(cli["%s [%s]" % (c, unit)])
            assert abs(x - py[c]) <= 6e-10 * abs(x) + 1e-12, (c, x, py[c])
    # the study's physics: the rebound force grows with the velocity
    f = np.array([r["F_rebound"] for r in dist[:3]])
    assert np.all(np.diff(f) > 0), f
