"""The Python module on the C library: the same numbers as `damper run`,
inputs from numpy arrays, parameters with units, errors as exceptions,
threads on clones, co-simulation, and fit() on data from the independent
generator."""

import concurrent.futures
import csv
import os
import subprocess
import sys

import numpy as np
import pytest

import damperlab

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
MONO = os.path.join(ROOT, "models", "monotube.yaml")
DAMPER = os.environ.get("DAMPERLAB_DAMPER", "damper")


def peak(r, path="dyno.F"):
    return r[path].max()


def test_same_numbers_as_damper_run(tmp_path):
    out = tmp_path / "run.csv"
    subprocess.run([DAMPER, "run", MONO, "-o", str(out), "--set",
                    "solver.t_end=0.5", "--set", "bleed.clicks=20"],
                   check=True, capture_output=True)
    with open(out) as f:
        rows = list(csv.reader(r for r in f if not r.startswith("#")))
    head = [h.split(" [")[0] for h in rows[0]]
    cli = np.array(rows[1:], dtype=float)
    m = damperlab.Model(MONO, set={"solver.t_end": 0.5})
    m.set("bleed.clicks", 20)
    r = m.run()
    assert r.units["dyno.F"] == "N" and r.units["rebound.p"] == "Pa"
    assert len(r.time) == len(cli)
    for name in ("dyno.F", "rebound.p", "gas.p"):
        col = cli[:, head.index(name)]
        # the CSV holds 10 significant digits of the same doubles
        tol = 6e-10 * np.abs(col) + 1e-12 * np.max(np.abs(col))
        assert np.all(np.abs(r[name] - col) <= tol)


def test_parameters_with_units_and_errors():
    m = damperlab.Model(MONO, set={"solver.t_end": 0.3})
    m.set("gas.p0", "16 bar")
    assert m.get("gas.p0") == pytest.approx(16e5)
    assert m.unit("gas.p0") == "Pa"
    with pytest.raises(damperlab.Error) as e:
        m.set("bleed.clik", 3)
    assert e.value.code == 2
    assert "component 'bleed' (bleed) has no parameter 'clik'" in str(e.value)
    with pytest.raises(damperlab.Error) as e:
        m.set("gas.p0", "5 kN")
    assert "expected a pressure" in str(e.value)
    with pytest.raises(damperlab.Error) as e:
        damperlab.Model(os.path.join(ROOT, "models", "nope.yaml"))
    assert e.value.code == 6 and "nope.yaml" in str(e.value)


def test_more_clicks_less_damping():
    m = damperlab.Model(MONO, set={"solver.t_end": 1.0})
    forces = []
    for clicks in (0, 10, 20, 40):
        m.set("bleed.clicks", clicks)
        forces.append(peak(m.run(outputs=["dyno.F"])))
    # the bleed bypasses the valves: opening it lowers the rebound peak
    assert all(a > b for a, b in zip(forces, forces[1:])), forces


def test_drive_from_numpy_arrays():
    m = damperlab.Model(MONO, set={"solver.t_end": 1.0})
    ref = m.run(outputs=["dyno.F", "dyno.v"])
    t = np.linspace(0, 1.2, 2401)
    m.drive("stroke", t, 0.025 * np.sin(2 * np.pi * 1.91 * t),
            interp="spline")
    r = m.run(outputs=["dyno.F", "dyno.v"])
    span = np.ptp(ref["dyno.F"])
    assert np.max(np.abs(r["dyno.F"] - ref["dyno.F"])) < 1e-3 * span
    # the velocity the dyno sees: the sine's derivative, 0.3 m/s peak
    assert np.max(r["dyno.v"]) == pytest.approx(2 * np.pi * 1.91 * 0.025,
                                                rel=1e-3)
    with pytest.raises(damperlab.Error) as e:
        m.drive("stroke", t[::-1], t)
    assert "increase" in str(e.value)


def test_model_from_text_closed_form():
    text = """
components:
  chamber: {type: chamber, V: 0.1 l, K: 1.5 GPa, p0: 50 bar}
  tube: {type: laminar_restriction, d: 1 mm, L: 20 mm, mu: 0.017 Pa*s}
  tank: {type: pressure_source, p: 1 bar}
connections:
  upper: [chamber.a, tube.a]
  lower: [tube.b, tank.a]
outputs: [chamber.p]
solver: {t_end: 5 ms, dt_out: 0.01 ms, rtol: 1e-8, atol: 1e-8}
"""
    m = damperlab.Model(text=text, name="drain.yaml")
    r = m.run()
    G = np.pi * 1e-3 ** 4 / (128 * 0.017 * 0.02)
    tau = 1e-4 / (1.5e9 * G)
    want = 1e5 + 49e5 * np.exp(-r.time / tau)
    assert np.max(np.abs(r["chamber.p"] - want)) < 1e-5 * 49e5


def test_clones_on_threads():
    base = damperlab.Model(MONO, set={"solver.t_end": 0.4})
    base.set("bleed.clicks", 5)
    models = [base.clone() for _ in range(3)]
    for k, m in enumerate(models):
        m.set("bleed.clicks", 10 * k)
    with concurrent.futures.ThreadPoolExecutor(3) as ex:
        par = list(ex.map(lambda m: m.run(outputs="dyno.F")["dyno.F"],
                          models))
    for k, m in enumerate(models):
        alone = damperlab.Model(MONO, set={"solver.t_end": 0.4,
                                           "bleed.clicks": 10 * k})
        assert np.array_equal(par[k], alone.run(outputs="dyno.F")["dyno.F"])
    assert not np.array_equal(par[0], par[2])


def test_cosimulation_steps():
    m = damperlab.Model(MONO, set={"solver.t_end": 0.2})
    ref = m.run(outputs="dyno.F")
    m.start(0.0)
    got = [m.read("dyno.F")]
    for k in range(1, 201):
        m.step(1e-3 * k)
        got.append(m.read("dyno.F"))
    assert m.time == pytest.approx(0.2)
    span = np.ptp(ref["dyno.F"])
    assert np.max(np.abs(np.array(got) - ref["dyno.F"])) < 1e-3 * span


def test_fit_returns_json(tmp_path):
    gen = os.path.join(ROOT, "tests", "diagnose", "indep", "gen.py")
    subprocess.run([sys.executable, "-W", "ignore", gen, "bench", "none",
                    "101", str(tmp_path)], check=True, capture_output=True)
    res = damperlab.fit(os.path.join(ROOT, "examples", "diagnose",
                                     "bench.yaml"),
                        [tmp_path / "data_1.csv"], args=["--max-iter", "3"])
    assert res["_exit_code"] == 0
    assert set(res["params"]) >= {"valve.A_port", "valve.h_pre"}
    # the fit lowers the misfit from its start
    assert res["train_rms"] < res["train_rms_initial"]
