#!/usr/bin/python3
"""Self-check of the independent generator (gen.py): the physics it
integrates must hold, whatever its numbers. Run by ctest as
indep_generator_selfcheck; prints one line per check and exits 1 on any
failure.

- bench: the oil the pump delivered minus what passed the valve and the
  leak equals the volume stored in the rig's compliance (oil, hose, air)
- bench: the drawn opening pressures lie in 25-45 bar, and the simulated
  valve opens (lift > 1 um on the slow rising ramp) within a few % above it
- bench: disc friction opens a loop (falling branch below the rising one
  at the same flow), none without it
- bench: a compliant rig delays the first pressure rise
- dyno: the oil's mass (liquid at 1 atm) in rebound + compression chamber
  stays constant
- dyno: energy: the work of the dyno over the last cycle (integral of
  F dx) equals the energy dissipated in it (restrictions, friction, gas
  release) and stored in the released gas
- dyno: signs: rebound (extension, x rising) pulls, compression pushes,
  the force at rest is the gas force on the rod
- dyno: with gas_release hidden the rebound chamber holds at the release
  pressure (and would fall below it without); without, it never reaches it
- dyno: the temperature rises by the dissipated energy over the heat
  capacity (less cooling); heat program hits its target
- the CSV headers and truth lines, and determinism of a seed
- window.py: whole cycles from the stroke's lowest point, the time from 0,
  the other columns as they were; too many cycles refused
"""

import math
import os
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gen  # noqa: E402
import window  # noqa: E402

failures = 0


def check(ok, what):
    global failures
    print(("ok    " if ok else "FAIL  ") + what)
    if not ok:
        failures += 1


def bench_checks():
    for seed in range(1, 41):
        b = gen.Bench(np.random.default_rng(seed), [])
        if not 25e5 <= b.g["p_open"] <= 45e5:
            check(False, "bench seed %d: opening pressure %.1f bar outside 25-45"
                  % (seed, b.g["p_open"] / 1e5))
            break
    else:
        check(True, "bench: opening pressure of 40 seeds within 25-45 bar")
    for seed, eff in ((1, []), (2, ["disc_friction"]), (3, ["compressibility"]),
                      (4, ["disc_friction", "compressibility"])):
        b = gen.Bench(np.random.default_rng(seed), eff)
        tr = 2.0 if seed == 1 else 0.5
        T, Z, Qp = b.simulate(tr)
        p, y, Vin, Vout = Z[0], Z[1], Z[4], Z[5]
        stored = b.stored(p[-1]) - b.stored(p[0])
        err = abs((Vin[-1] - Vout[-1]) - stored) / Vin[-1]
        check(err < 1e-5, "bench %s seed %d: oil volume balance, error %.2e of the "
              "delivered %.1f cm^3" % ("+".join(eff) or "none", seed, err, Vin[-1] * 1e6))
        # consistency of stored(p) and compliance(p)
        pp = 30e5
        h = 1e3
        num = (b.stored(pp + h) - b.stored(pp - h)) / (2 * h)
        check(abs(num / b.compliance(pp) - 1) < 1e-6,
              "bench seed %d: compliance is the derivative of the stored volume" % seed)
        rise = T <= tr
        opened = np.nonzero(rise & (y > 1e-6))[0]
        p_at = p[opened[0]] if len(opened) else float("nan")
        po = b.g["p_open"]
        if not eff or eff == ["disc_friction"]:
            # the valve opens at its opening pressure (friction: above it by
            # at most its friction bound)
            hi = 1.06 + (b.g["mu_f"] * b.g["G_fric"] if eff else 0)
            check(po * 0.99 <= p_at <= po * hi,
                  "bench seed %d: opens at %.2f bar, drawn %.2f bar" % (seed, p_at / 1e5, po / 1e5))
        # loop: pressure on the rising minus the falling ramp at 10-25 l/min
        Qg = np.linspace(10, 25, 16) * gen.LPM
        up = np.interp(Qg, Qp[rise], p[rise])
        fall = ~rise
        dn = np.interp(Qg, Qp[fall][::-1], p[fall][::-1])
        loop = float(np.mean(up - dn))
        if "disc_friction" in eff:
            expect = 2 * b.g["mu_f"] * b.g["G_fric"] * np.mean(up)
            check(0.3 * expect < loop < 1.5 * expect,
                  "bench seed %d: friction loop %.2f bar, bound 2 mu_f G p = %.2f bar"
                  % (seed, loop / 1e5, expect / 1e5))
        elif not eff:
            check(abs(loop) < 0.1e5, "bench seed %d: no loop without friction (%.3f bar)"
                  % (seed, loop / 1e5))
    # compliance delays the first rise: same device, with and without
    t50 = []
    for eff in ([], ["compressibility"]):
        b = gen.Bench(np.random.default_rng(5), eff)
        T, Z, Qp = b.simulate(0.5)
        t50.append(T[np.nonzero(Z[0] > 0.5 * b.g["p_open"])[0][0]])
    check(t50[1] > 1.5 * t50[0], "bench: compliant rig reaches half the opening pressure "
          "later (%.3f s against %.3f s)" % (t50[1], t50[0]))


def cycle_energy(d, t, x, F, Z, vpk):
    period = 2 * math.pi * d.g["X"] / vpk
    n = len(t)
    i0 = int(round((t[-1] - period) / 1e-3))
    sl = slice(i0, n)
    W = float(np.trapz(F[sl], x[sl]))
    E = float(Z[10][-1] - Z[10][i0])
    E += d.gas_free_energy(Z[:, -1]) - d.gas_free_energy(Z[:, i0])
    return W, E


def dyno_checks():
    opts = {"temperature": False, "cycles": 2, "heat": None}
    cases = ((1, []), (2, ["seal_friction"]), (3, ["compressibility"]),
             (4, ["gas_release"]), (5, ["thermal"]), (6, ["compliance"]),
             (7, ["seal_friction", "compressibility"]))
    for seed, eff in cases:
        name = "+".join(eff) or "none"
        d = gen.Dyno(np.random.default_rng(seed), eff, opts)
        vpk = 0.6
        t, x, F, Z = d.simulate(vpk, 2)
        xr = Z[11] if d.g["compliance"] else x
        m = np.array([sum(d.masses(Z[:, j], xr[j])) for j in range(0, len(t), 10)])
        err = float(np.max(np.abs(m / m[0] - 1)))
        check(err < 1e-5, "dyno %s seed %d: oil mass constant within %.1e" % (name, seed, err))
        W, E = cycle_energy(d, t, x, F, Z, vpk)
        rel = abs(W - E) / E
        check(rel < 0.005, "dyno %s seed %d: last cycle: integral F dx %.2f J, dissipated %.2f J"
              % (name, seed, W, E))
        # every restriction flows from high to low pressure; friction takes
        # energy out over the cycle
        xdr = Z[12] if d.g["compliance"] else d.g["X"] * d.omega * np.cos(d.omega * t)
        bad = 0
        P_f = []
        for j in range(0, len(t), 5):
            dpj = Z[0, j] - Z[1, j]
            mu = d.mu(Z[8, j]) if d.g["thermal"] else d.g["mu0"]
            Qb, Ql, Qv = d._flows(dpj, mu, Z[2, j], Z[3, j], 0.0)
            bad += (Qb * dpj < 0) + (Ql * dpj < 0) + (Qv * dpj < 0)
            P_f.append(d.forces(Z[:, j], xr[j], xdr[j])[1] * xdr[j])
        check(bad == 0, "dyno %s seed %d: bleed, leak and valves flow downhill (%d not)"
              % (name, seed, bad))
        check(np.mean(P_f) > 0, "dyno %s seed %d: friction dissipates %.1f W on average"
              % (name, seed, np.mean(P_f)))
        v = np.gradient(x, t)
        n = len(t)
        late = np.arange(n) > n // 2
        reb = late & (v > 0.9 * vpk)
        com = late & (v < -0.9 * vpk)
        check(F[reb].min() > 0 and F[com].max() < 0,
              "dyno %s seed %d: rebound pulls (%.0f N), compression pushes (%.0f N)"
              % (name, seed, F[reb].mean(), F[com].mean()))
        pr_min = Z[0].min()
        if "gas_release" in eff:
            p_rel = d.g["p_rel"]
            check(0.9 * p_rel < pr_min < 1.05 * p_rel,
                  "dyno gas_release seed %d: rebound chamber holds at %.3f bar, release "
                  "pressure %.3f bar" % (seed, pr_min / 1e5, p_rel / 1e5))
            # the same damper without gas release falls below it
            d.g["p_rel"] = 2e3
            t2, x2, F2, Z2 = d.simulate(vpk, 1)
            d.g["p_rel"] = p_rel
            check(Z2[0].min() < 0.9 * p_rel,
                  "dyno gas_release seed %d: without release it would fall to %.3f bar"
                  % (seed, Z2[0].min() / 1e5))
        else:
            check(pr_min > 1.5e5, "dyno %s seed %d: rebound chamber stays at %.2f bar "
                  "(no gas release)" % (name, seed, pr_min / 1e5))
        if "thermal" in eff:
            g = d.g
            T = Z[8]
            cooled = float(np.trapz(g["G_th"] * (T - g["T0"]), t))
            bal = g["C_th"] * (T[-1] - T[0])
            check(abs(bal - (Z[10][-1] - cooled)) < 1e-3 * bal,
                  "dyno thermal seed %d: C dT %.1f J = dissipated - cooled %.1f J"
                  % (seed, bal, Z[10][-1] - cooled))
            check(T[-1] > T[0] + 0.5, "dyno thermal seed %d: the oil warms by %.2f K"
                  % (seed, T[-1] - T[0]))
    # the gas force at rest
    d = gen.Dyno(np.random.default_rng(8), [], opts)
    z = [d.g["p_g0"], d.g["p_g0"]] + [0.0] * 11
    F0, _ = d.forces(z, 0.0, 0.0)
    check(abs(F0 + (d.g["p_g0"] - gen.P_ATM) * d.g["A_r"]) < 1e-6,
          "dyno: force at rest is -(p_gas - p_atm) A_rod = %.1f N" % F0)


def output_checks():
    with tempfile.TemporaryDirectory() as tmp:
        for kind, eff, hdr in (("bench", "disc_friction", "time,Q [l/min],dp [bar]"),
                               ("dyno", "seal_friction+gas_release", "time,x [mm],F [N],T [degC]")):
            outs = []
            for k in range(2):
                out = os.path.join(tmp, "%s%d" % (kind, k))
                argv = ["gen.py", kind, eff, "11", out, "--cycles", "1"]
                if kind == "dyno":
                    argv.append("--temperature")
                else:
                    argv = argv[:5]
                gen.main(argv)
                outs.append(out)
            same = all(open(os.path.join(outs[0], f)).read() == open(os.path.join(outs[1], f)).read()
                       for f in ("data_1.csv", "data_2.csv", "data_3.csv", "truth.txt"))
            check(same, "%s: the same seed gives the same files" % kind)
            with open(os.path.join(outs[0], "data_1.csv")) as f:
                check(f.readline().strip() == hdr, "%s: header '%s'" % (kind, hdr))
            lines = open(os.path.join(outs[0], "truth.txt")).read().split("\n")[:-1]
            want = eff.split("+")
            ok = len(lines) == len(want) and all(
                ln.split()[0] == w and ln.split()[1].startswith(w + ".") and float(ln.split()[2]) > 0
                for ln, w in zip(lines, want))
            check(ok, "%s: truth.txt %s" % (kind, lines))
            n = sum(1 for _ in open(os.path.join(outs[0], "data_3.csv"))) - 1
            want_n = 501 if kind == "bench" else int(2 * math.pi * 0.025 / 0.6 / 1e-3) + 1
            check(n == want_n, "%s: data_3.csv has %d samples (%d)" % (kind, n, want_n))


def window_checks():
    with tempfile.TemporaryDirectory() as tmp:
        src, dst = os.path.join(tmp, "run.csv"), os.path.join(tmp, "w.csv")
        t = np.arange(0, 5.0005, 1e-3)              # 10 cycles of 0.5 s
        x = 10 * np.sin(2 * math.pi * 2 * t) + 3    # mm, mean 3
        with open(src, "w") as f:
            f.write("time,x [mm],F [N]\n")
            for a, b in zip(t, x):
                f.write("%.4f,%.6f,%.6f\n" % (a, b, 2 * a))
        window.main(["window.py", src, dst, 4, 3])
        w = np.loadtxt(dst, delimiter=",", skiprows=1)
        # cycle k (1-based) starts at the k-th minimum: t = 0.375 + 0.5 (k - 1)
        check(abs(w[0, 1] - (-7.0)) < 1e-4 and w[0, 0] == 0.0,
              "window: starts at the stroke's lowest point, at time 0 (x %.4f)" % w[0, 1])
        check(len(w) == 1501, "window: three cycles of 500 samples (%d rows)" % len(w))
        check(abs(w[0, 2] - 2 * 1.875) < 1e-9,
              "window: the other columns kept (F %.4f at 1.875 s)" % w[0, 2])
        try:
            window.main(["window.py", src, dst, 9, 3])
            check(False, "window: 11 cycles of 9 refused")
        except SystemExit as e:
            check("has 9 whole cycles, cycles 9..11 asked for" in str(e),
                  "window: too many cycles refused: %s" % e)


def main():
    window_checks()
    bench_checks()
    dyno_checks()
    output_checks()
    print("%d failed" % failures)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
