#!/usr/bin/python3
"""Independent data generator for `damper diagnose` (issue #10).

    gen.py KIND EFFECTS SEED OUTDIR [--temperature] [--cycles N] [--heat K]

KIND    bench | dyno
EFFECTS none, one effect, or two joined by '+':
        bench: disc_friction, compressibility
        dyno:  seal_friction, compressibility, gas_release (alias cavitation),
               thermal, compliance

Writes OUTDIR/data_1.csv .. data_3.csv and OUTDIR/truth.txt.

This file shares no code and no equations' implementation with damperlab's
component library: it is its own formulation of a shim-valve flow bench and
of a monotube damper on a dyno (see README.md next to it). Every geometry
and effect strength is drawn from the seed (numpy default_rng(seed)).
"""

import math
import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

P_ATM = 101325.0
BAR = 1e5
LPM = 1e-3 / 60.0  # 1 l/min in m^3/s

BENCH_EFFECTS = ("disc_friction", "compressibility")
DYNO_EFFECTS = ("seal_friction", "compressibility", "gas_release", "thermal",
                "compliance")


# ----------------------------------------------------------------- helpers

def splus(u, w):
    """Smooth max(u, 0) of half-width w (hyperbola)."""
    return 0.5 * (u + math.sqrt(u * u + w * w))


def softplus(u, w):
    """Smooth max(u, 0) of width w with an exponential tail."""
    r = u / w
    if r > 30.0:
        return u
    return w * math.log1p(math.exp(r))


def sabs(u, w):
    return math.sqrt(u * u + w * w)


def two_term_flow(dp, a, b):
    """Flow Q of a restriction with dp = a Q + b Q|Q| (laminar + turbulent
    losses added, the laminar term dominating at small Q)."""
    s = 1.0 if dp >= 0.0 else -1.0
    adp = abs(dp)
    if b <= 0.0:
        return dp / a
    disc = a * a + 4.0 * b * adp
    # (-a + sqrt(a^2 + 4 b |dp|)) / (2 b), written without cancellation
    return s * 2.0 * adp / (a + math.sqrt(disc))


# ------------------------------------------------------------------- bench

class Bench:
    """Pump -> rig volume (oil, hose, entrained air) -> shim-stack valve.

    States: p (rig pressure above the downstream, Pa), y (disc lift at the
    seat, m; negative = pressed into the seat), u (lift rate), s (disc
    friction state, Dahl, in [-1, 1]), Vin, Vout (integrated volumes of the
    pump and of valve + leak, for the volume check).
    """

    def __init__(self, rng, effects):
        self.effects = effects
        g = {}
        # --- oil
        g["rho"] = rng.uniform(850.0, 880.0)
        g["mu"] = rng.uniform(0.012, 0.022)
        # --- valve geometry
        r_c = rng.uniform(3.5e-3, 5.0e-3)           # clamp radius
        r_s = rng.uniform(7.0e-3, 9.0e-3)           # seat radius
        b_l = rng.uniform(0.3e-3, 0.8e-3)           # seat land width
        E = rng.uniform(195e9, 212e9)
        nu = 0.3
        n_disc = int(rng.integers(3, 7))
        t = np.sort(rng.choice([0.15e-3, 0.20e-3, 0.25e-3, 0.30e-3],
                               size=n_disc))[::-1]
        hoop = rng.uniform(2.0, 3.0)
        # radial-strip stiffness of a disc clamped at r_c, loaded at r_s:
        # a wedge cantilever of width r dtheta, corrected for the hoop
        # stiffness the strips leave out (factor hoop)
        J = (r_s ** 2 * math.log(r_s / r_c) - 2.0 * r_s * (r_s - r_c)
             + 0.5 * (r_s ** 2 - r_c ** 2))
        k_i = hoop * 2.0 * math.pi * E * t ** 3 / (12.0 * (1 - nu ** 2) * J)
        # the seed's stack: its disc thicknesses scaled together so that the
        # stack's linear stiffness (as a pressure per lift on the loaded
        # annulus) is the drawn one, 80-200 bar/mm
        A_p = rng.uniform(0.90, 1.05) * math.pi * (r_s ** 2 - r_c ** 2)
        S = rng.uniform(80e5, 200e5) / 1e-3
        scale = (S * A_p / float(np.sum(k_i))) ** (1 / 3)
        t = t * scale
        k_i = k_i * scale ** 3
        k1 = float(np.sum(k_i))
        # second stage: a smaller disc behind a spacer engages after y_c
        k2 = k1 * rng.uniform(0.3, 1.0)
        y_c = rng.uniform(0.04e-3, 0.12e-3)
        # membrane stiffening of the front discs
        d_m = rng.uniform(2.5, 4.0) * float(np.mean(t)) * 1.5
        p_open = rng.uniform(25e5, 45e5)
        F_pre = p_open * A_p
        g.update(r_c=r_c, r_s=r_s, b_l=b_l, E=E, n_disc=n_disc, t=t, hoop=hoop,
                 k1=k1, k2=k2, y_c=y_c, d_m=d_m, A_p=A_p, p_open=p_open,
                 F_pre=F_pre, k_discs=k_i)
        self.g = g
        # preload deflection h_pre: F_stack(h_pre) = F_pre (no 2nd stage yet)
        h = F_pre / k1
        for _ in range(60):
            f = k1 * h * (1 + (h / d_m) ** 2 / 3.0) - F_pre
            df = k1 * (1 + (h / d_m) ** 2)
            h -= f / df
        g["h_pre"] = h
        # --- ports: n holes in parallel, laminar + turbulent
        n_p = int(rng.integers(3, 7))
        A_port = rng.uniform(30e-6, 70e-6)
        d_p = math.sqrt(4 * A_port / (n_p * math.pi))
        L_p = rng.uniform(4e-3, 8e-3)
        Cd_p = rng.uniform(0.6, 0.75)
        g.update(n_p=n_p, A_port=A_port, d_p=d_p, L_p=L_p, Cd_p=Cd_p)
        g["a_port"] = 128 * g["mu"] * L_p / (n_p * math.pi * d_p ** 4)
        g["b_port"] = g["rho"] / (2 * (Cd_p * A_port) ** 2)
        g["Cd_g"] = rng.uniform(0.6, 0.75)
        g["h_r"] = rng.uniform(0.5e-6, 1.5e-6)      # seat roughness gap
        g["c_jet"] = rng.uniform(0.2, 0.6)
        # --- disc dynamics and seat (Hertz-like penalty)
        g["m_d"] = rng.uniform(0.5e-3, 2.0e-3)
        zeta = rng.uniform(0.3, 0.8)
        g["c_d"] = zeta * 2 * math.sqrt(k1 * g["m_d"])
        d_pre = rng.uniform(2e-6, 5e-6)            # seat indentation at preload
        g["k_h"] = F_pre / d_pre ** 1.5
        k_seat = 1.5 * g["k_h"] * math.sqrt(d_pre)
        g["c_seat"] = rng.uniform(0.3, 0.8) * 2 * math.sqrt(k_seat * g["m_d"])
        g["eps_seat"] = 0.1e-6
        # --- laminar leak past the valve (a clearance in the valve body)
        q_leak = rng.uniform(0.02, 0.08) * LPM
        g["G_leak"] = q_leak / 35e5
        # --- disc friction (Dahl state on the lift): bound mu_f G F_stack,
        # G from virtual work: contact j carries the load of the discs behind
        # it (shared by stiffness) and slips by its mean thickness times the
        # slope alpha y / (r_s - r_c) of the bent disc
        alpha = rng.uniform(1.5, 2.0)
        shares = np.cumsum(k_i[::-1])[::-1] / k1   # load behind disc j
        G = 0.0
        for j in range(n_disc - 1):
            G += shares[j + 1] * 0.5 * (t[j] + t[j + 1])
        G *= alpha / (r_s - r_c)
        g["G_fric"] = G
        mu_f = rng.uniform(0.12, 0.35)
        g["mu_f"] = mu_f if "disc_friction" in effects else 0.0
        g["d_presl"] = rng.uniform(0.5e-6, 2.0e-6)
        # --- rig: oil volume, hose, entrained air
        g["V_oil"] = rng.uniform(40e-6, 120e-6)
        g["K0"] = rng.uniform(1.4e9, 1.7e9)
        g["K1"] = rng.uniform(6.0, 10.0)
        g["p_s"] = rng.uniform(80e5, 200e5)
        g["kappa"] = rng.uniform(1.0, 1.3)
        x_air_c = rng.uniform(0.001, 0.004)
        K_target = math.exp(rng.uniform(math.log(1.2e8), math.log(6e8)))
        x_air_0 = rng.uniform(0.0, 3e-4)
        C_h0 = rng.uniform(0.5e-14, 2e-14)
        if "compressibility" in effects:
            g["x_air"] = x_air_c
            p_nom = p_open + 10e5
            C_rest = self._C_oil_air(p_nom, g, 0.0)
            g["C_h0"] = max(1e-4 / K_target - C_rest, 1e-14) * (1 + p_nom / g["p_s"])
        else:
            g["x_air"] = x_air_0
            g["C_h0"] = C_h0
        # --- pump: ripple and one switching disturbance
        g["rip_a"] = rng.uniform(0.005, 0.015)
        g["rip_f"] = rng.uniform(25.0, 70.0)
        g["rip_ph"] = rng.uniform(0, 2 * math.pi)
        g["dip_q"] = rng.uniform(10.0, 20.0) * LPM
        g["dip_depth"] = rng.uniform(0.4, 1.2) * LPM
        g["dip_dur"] = rng.uniform(0.02, 0.06)
        # --- sensors
        g["dp_noise"] = 0.15e5
        g["dp_off"] = rng.uniform(-0.3e5, 0.3e5)
        g["q_noise"] = 0.02 * LPM
        self.rng = rng

    # rig compliance dV/dp and stored volume S(p) (p gauge)
    @staticmethod
    def _C_oil_air(p, g, C_h0):
        K = g["K0"] + g["K1"] * p
        c = g["V_oil"] / K
        pa = P_ATM + max(p, -0.9 * P_ATM)
        Vg = g["x_air"] * g["V_oil"] * (P_ATM / pa) ** (1 / g["kappa"])
        c += Vg / (g["kappa"] * pa)
        c += C_h0 / (1 + p / g["p_s"])
        return c

    def compliance(self, p):
        return self._C_oil_air(p, self.g, self.g["C_h0"])

    def stored(self, p):
        g = self.g
        S = g["V_oil"] * math.log(1 + g["K1"] * p / g["K0"]) / g["K1"]
        S += g["C_h0"] * g["p_s"] * math.log(1 + p / g["p_s"])
        Vg0 = g["x_air"] * g["V_oil"]
        S += Vg0 - Vg0 * (P_ATM / (P_ATM + p)) ** (1 / g["kappa"])
        return S

    # elastic force of the stack at lift y (deflection h_pre + y)
    def F_stack(self, y):
        g = self.g
        d = g["h_pre"] + y
        F = g["k1"] * d * (1 + (d / g["d_m"]) ** 2 / 3.0)
        F += g["k2"] * splus(y - g["y_c"], 5e-6)
        return F

    def pump(self, t, tr):
        g = self.g
        Q = 30 * LPM * (t / tr if t <= tr else max(2 - t / tr, 0.0))
        Qr = Q * (1 + g["rip_a"] * math.sin(2 * math.pi * g["rip_f"] * t + g["rip_ph"]))
        t0 = g["dip_q"] / (30 * LPM) * tr
        if t0 <= t <= t0 + g["dip_dur"]:
            Qr -= g["dip_depth"] * 0.5 * (1 - math.cos(2 * math.pi * (t - t0) / g["dip_dur"]))
        return max(Qr, 0.0)

    def valve_flow(self, p, y):
        """Flow through ports and curtain in series, and the pressure under
        the disc."""
        g = self.g
        h = splus(y, 0.2e-6) + g["h_r"]
        a_gap = 6 * g["mu"] * math.log((g["r_s"] + g["b_l"]) / g["r_s"]) / (math.pi * h ** 3)
        b_gap = g["rho"] / (2 * (g["Cd_g"] * 2 * math.pi * g["r_s"] * h) ** 2)
        Q = two_term_flow(p, g["a_port"] + a_gap, g["b_port"] + b_gap)
        ps = p - (g["a_port"] * Q + g["b_port"] * Q * abs(Q))
        return Q, ps

    def rhs(self, t, z, tr):
        g = self.g
        p, y, u, s = z[0], z[1], z[2], z[3]
        Qp = self.pump(t, tr)
        Qv, ps = self.valve_flow(p, y)
        Ql = g["G_leak"] * p
        dp = (Qp - Qv - Ql) / self.compliance(p)
        pen = splus(-y, g["eps_seat"])
        F_seat = g["k_h"] * pen ** 1.5 - g["c_seat"] * u * pen / (pen + g["eps_seat"])
        F_hyd = g["A_p"] * ps + g["c_jet"] * g["rho"] * Qv * abs(Qv) / g["A_port"]
        F_el = self.F_stack(y)
        Phi = g["mu_f"] * g["G_fric"] * max(F_el, 0.0)
        du = (F_hyd + F_seat - F_el - g["c_d"] * u - Phi * s) / g["m_d"]
        ds = (u - sabs(u, 1e-7) * s) / g["d_presl"] if g["mu_f"] > 0 else 0.0
        return [dp, u, du, ds, Qp, Qv + Ql]

    def simulate(self, tr):
        g = self.g
        y0 = -(g["F_pre"] / g["k_h"]) ** (2 / 3)
        z0 = [0.0, y0, 0.0, 0.0, 0.0, 0.0]
        t_out = np.round(np.arange(0, 2 * tr + 1e-9, 0.002), 6)
        t_dip = g["dip_q"] / (30 * LPM) * tr
        # pieces split at the input's kinks
        cuts = sorted({0.0, t_dip, t_dip + g["dip_dur"], tr, 2 * tr})
        T, Z = [], []
        z = z0
        for a, b in zip(cuts[:-1], cuts[1:]):
            sel = t_out[(t_out >= a) & (t_out < b)] if b < 2 * tr else t_out[t_out >= a]
            sel = np.unique(np.concatenate([[a], sel, [b]]))
            sol = solve_ivp(self.rhs, (a, b), z, method="LSODA", t_eval=sel,
                            args=(tr,), rtol=1e-7, atol=[1e-1, 1e-10, 1e-6, 1e-6, 1e-12, 1e-12],
                            max_step=0.05 / g["rip_f"] * 10)
            if not sol.success:
                raise RuntimeError("bench integration failed: " + sol.message)
            T.append(sol.t)
            Z.append(sol.y)
            z = sol.y[:, -1]
        T = np.concatenate(T)
        Z = np.concatenate(Z, axis=1)
        keep = np.isin(np.round(T, 6), t_out)
        T, Z = T[keep], Z[:, keep]
        _, idx = np.unique(np.round(T, 6), return_index=True)
        T, Z = T[idx], Z[:, idx]
        Qp = np.array([self.pump(tt, tr) for tt in T])
        return T, Z, Qp

    def write(self, outdir, files_seed):
        g = self.g
        res = []
        for i, tr in enumerate((2.0, 1.0, 0.5), start=1):
            T, Z, Qp = self.simulate(tr)
            rng = np.random.default_rng([files_seed, i])
            Qm = Qp + g["q_noise"] * rng.standard_normal(len(T))
            # the flow meter's low-flow cutoff: below 0.05 l/min it reads 0
            Qm[Qm < 0.05 * LPM] = 0.0
            dpm = Z[0] + g["dp_off"] + g["dp_noise"] * rng.standard_normal(len(T))
            with open(os.path.join(outdir, "data_%d.csv" % i), "w") as f:
                f.write("time,Q [l/min],dp [bar]\n")
                for tt, q, d in zip(T, Qm, dpm):
                    f.write("%.6g,%.6f,%.6f\n" % (tt, q / LPM, d / BAR))
            res.append((T, Z, Qp))
        return res

    def truth(self, res):
        g = self.g
        lines = []
        for e in self.effects:
            if e == "disc_friction":
                lines.append("disc_friction disc_friction.mu_f %.6g" % g["mu_f"])
            elif e == "compressibility":
                # the rig's compliance at the mean of the true rig pressure
                # over every sample of the three files
                p_mean = float(np.mean(np.concatenate([r[1][0] for r in res])))
                C = self.compliance(p_mean)
                lines.append("compressibility compressibility.K %.6g" % (1e-4 / C))
                g["p_mean"] = p_mean
                g["C_mean"] = C
        return lines


# -------------------------------------------------------------------- dyno

class Dyno:
    """Monotube damper on a dyno: rebound chamber (rod side, r), compression
    chamber (c) over a massless floating piston and a polytropic gas charge.
    x is the extension (rod out) from mid-stroke; F the force the dyno
    applies to the rod in +x (tension positive), measured at the body.

    States: p_r, p_c (absolute, Pa); a_r, a_c (opening areas of the rebound
    and compression blow-off valves, first-order lag); s0, s1 (Dahl states of
    the rod seal and of the extra piston-band friction); G_r, G_c (released
    gas, m^3 at 1 atm); T (oil temperature, degC); T_m (temperature sensor);
    E (dissipated energy, J); then x_d, v_d (rod, with a series compliance).
    """

    NS = 13

    def __init__(self, rng, effects, opts):
        self.effects = effects
        self.opts = opts
        g = {}
        g["X"] = 0.025
        D = rng.uniform(40e-3, 50e-3)
        d = rng.uniform(12e-3, 16e-3)
        g.update(D=D, d=d, A_p=math.pi * D * D / 4, A_r=math.pi * d * d / 4)
        g["A_a"] = g["A_p"] - g["A_r"]
        g["V_r0"] = g["A_a"] * rng.uniform(60e-3, 100e-3)
        g["V_c0"] = g["A_p"] * rng.uniform(40e-3, 80e-3)
        g["V_g0"] = g["A_p"] * rng.uniform(70e-3, 140e-3)
        g["n_gas"] = rng.uniform(1.05, 1.3)
        # oil: density, viscosity at T_0 and its temperature coefficient,
        # liquid bulk modulus K0 + K1 (p - p_atm)
        g["rho"] = rng.uniform(850.0, 880.0)
        g["mu0"] = rng.uniform(0.012, 0.025)
        g["beta_mu"] = rng.uniform(0.025, 0.035)
        g["K0"] = rng.uniform(1.4e9, 1.7e9)
        g["K1"] = rng.uniform(6.0, 10.0)
        g["kappa"] = rng.uniform(1.0, 1.2)     # polytropic exponent of bubbles
        x_air_c = rng.uniform(0.01, 0.04)
        x_air_0 = rng.uniform(0.0, 0.001)
        g["x_air"] = x_air_c if "compressibility" in effects else x_air_0
        # bleed: a needle orifice (short: turbulent, laminar only at small
        # Reynolds numbers) in parallel with a long narrow passage through
        # the piston rod (laminar up to Re ~ 2000: its flow follows the
        # viscosity)
        g["d_b"] = rng.uniform(1.0e-3, 1.6e-3)
        g["L_b"] = rng.uniform(1e-3, 3e-3)
        g["Cd_b"] = rng.uniform(0.6, 0.75)
        g["d_p"] = rng.uniform(0.9e-3, 1.3e-3)
        g["L_pass"] = rng.uniform(15e-3, 30e-3)
        g["L_land"] = rng.uniform(1e-3, 3e-3)    # valve seat land (laminar)
        # annular leakage past the piston band
        g["h_l"] = rng.uniform(10e-6, 30e-6)
        g["L_l"] = rng.uniform(8e-3, 15e-3)
        # blow-off valves: cracking pressure, opening area growing with the
        # pressure above it and saturating at A_max, a laminar slit term
        g["pcr_r"] = rng.uniform(3e5, 8e5)
        g["pcr_c"] = rng.uniform(1.5e5, 4e5)
        g["Cd_v"] = rng.uniform(0.6, 0.75)
        g["tau_o"] = rng.uniform(0.1e-3, 0.3e-3)   # opening lag
        g["tau_c"] = rng.uniform(0.5e-3, 1.5e-3)   # closing lag (squeeze film)
        g["w_v"] = rng.uniform(0.3e5, 0.8e5)
        # saturation: A_max this factor above the area at the 0.6 m/s point
        g["A_sat_r"] = rng.uniform(1.3, 2.0)
        g["A_sat_c"] = rng.uniform(1.3, 2.0)
        dp_r6 = rng.uniform(9e5, 16e5)        # rebound drop at 0.6 m/s
        dp_c6 = rng.uniform(3e5, 8e5)          # compression drop at 0.6 m/s
        dp_c6_cav = rng.uniform(5e5, 8e5)
        if "gas_release" in effects:
            dp_c6 = dp_c6_cav
        self.g = g
        g["slope_r"], g["A_max_r"] = self._design(dp_r6, g["pcr_r"], g["A_sat_r"])
        g["slope_c"], g["A_max_c"] = self._design(dp_c6, g["pcr_c"], g["A_sat_c"])
        g["dp_r6"], g["dp_c6"] = dp_r6, dp_c6
        # gas release (the cavitation of real dampers): release pressure, rates
        p_rel_c = rng.uniform(0.5e5, 0.95e5)
        p_rel_0 = rng.uniform(2e3, 5e3)
        g["p_rel"] = p_rel_c if "gas_release" in effects else p_rel_0
        g["k_rel"] = rng.uniform(300.0, 1000.0)
        g["k_abs"] = rng.uniform(2.0, 10.0)
        # gas charge (absolute, at mid-stroke and T_0): high enough to keep
        # the rebound chamber above 2 bar at 0.6 m/s; with gas_release hidden
        # low enough that it would fall below the release pressure
        lo = max(3e5, dp_c6 + 2.5e5)
        u = rng.uniform()
        if "gas_release" in effects:
            g["p_g0"] = max(3e5, dp_c6 + g["p_rel"] - (0.8e5 + 1.2e5 * u))
        elif "compressibility" in effects:
            # free air shows at low pressures: a charge at most 3 bar above
            # the lowest safe one
            g["p_g0"] = lo + 3e5 * u
        else:
            g["p_g0"] = lo + (max(15e5, lo) - lo) * u
        # rod seal (always) and the extra friction (seal_friction)
        g["F_s0"] = rng.uniform(20.0, 50.0)
        g["f_sp"] = rng.uniform(0.3, 1.0) / 1e5   # N per Pa of rebound pressure
        g["c_s"] = rng.uniform(10.0, 40.0)        # viscous, N s/m
        g["d_s0"] = rng.uniform(20e-6, 60e-6)
        Fc = rng.uniform(40.0, 150.0)
        g["Fc"] = Fc if "seal_friction" in effects else 0.0
        g["d_s1"] = rng.uniform(20e-6, 80e-6)
        # thermal: heat capacity, cooling, ambient = start temperature
        C_th = math.exp(rng.uniform(math.log(40.0), math.log(150.0)))
        g["C_th"] = C_th
        g["G_th"] = rng.uniform(1.5, 4.0)
        g["T0"] = rng.uniform(22.0, 28.0)
        g["tau_T"] = rng.uniform(0.5, 2.0)        # sensor lag
        g["thermal"] = "thermal" in effects
        # series compliance (rig, eyes, load cell) and the rod's mass
        k_s = rng.uniform(50e3, 300e3) * 1e3 / 1e3
        g["k_s"] = k_s
        g["m_rod"] = rng.uniform(0.4, 1.0)
        g["c_ser"] = rng.uniform(0.05, 0.2) * 2 * math.sqrt(k_s * g["m_rod"])
        g["compliance"] = "compliance" in effects
        # sensors
        g["F_noise"] = rng.uniform(5.0, 8.0)
        g["F_off"] = rng.uniform(-15.0, 15.0)
        g["x_noise"] = 2e-6
        g["T_noise"] = 0.1
        g["heat_K"] = None
        self.rng = rng
        self.timing = []
        m_r = g["V_r0"] / self.v(g["p_g0"])
        m_c = g["V_c0"] / self.v(g["p_g0"])
        g["m_tot"] = m_r + m_c

    # -- oil: specific volume (per unit liquid volume at 1 atm) with free air
    def v(self, p):
        g = self.g
        vl = (1 + g["K1"] * (p - P_ATM) / g["K0"]) ** (-1 / g["K1"])
        return vl + g["x_air"] * (P_ATM / p) ** (1 / g["kappa"])

    def dv(self, p):
        g = self.g
        K = g["K0"] + g["K1"] * (p - P_ATM)
        vl = (1 + g["K1"] * (p - P_ATM) / g["K0"]) ** (-1 / g["K1"])
        return -vl / K - g["x_air"] / g["kappa"] * (P_ATM / p) ** (1 / g["kappa"]) / p

    def mu(self, T):
        g = self.g
        return g["mu0"] * math.exp(-g["beta_mu"] * (T - g["T0"]))

    def _valve_area(self, dp, pcr, slope, A_max):
        g = self.g
        lin = slope * softplus(dp - pcr, g["w_v"])
        return A_max * math.tanh(lin / A_max)

    def _flows(self, dp, mu, a_r, a_c, vrel):
        """Flows r -> c (m^3/s) of bleed, leakage, rebound and compression
        valves at dp = p_r - p_c, and their dissipated power."""
        g = self.g
        rho = g["rho"]
        A_b = math.pi * g["d_b"] ** 2 / 4
        a = 128 * mu * g["L_b"] / (math.pi * g["d_b"] ** 4)
        b = rho / (2 * (g["Cd_b"] * A_b) ** 2)
        Qb = two_term_flow(dp, a, b)
        A_q = math.pi * g["d_p"] ** 2 / 4
        a = 128 * mu * g["L_pass"] / (math.pi * g["d_p"] ** 4)
        b = rho / (2 * (0.8 * A_q) ** 2)
        Qb += two_term_flow(dp, a, b)
        Gl = math.pi * g["D"] * g["h_l"] ** 3 / (12 * mu * g["L_l"])
        Ql = Gl * dp + math.pi * g["D"] * g["h_l"] * vrel / 2
        Qv = 0.0
        for A, sgn in ((a_r, 1.0), (a_c, -1.0)):
            if A > 1e-12:
                # slit of height A / (pi D_v) around a 20 mm seat: laminar
                # term 12 mu L / (w h^3), w = pi * 20 mm, L the land width
                h = A / (math.pi * 20e-3)
                al = 12 * mu * g["L_land"] / (math.pi * 20e-3 * h ** 3)
                bt = rho / (2 * (g["Cd_v"] * A) ** 2)
                q = two_term_flow(sgn * dp, al, bt)
                Qv += sgn * max(q, 0.0) if sgn * dp > 0 else 0.0
        return Qb, Ql, Qv

    def _design(self, dp6, pcr, sat):
        """Area slope and largest area that make the valve (with bleed and
        leak) pass the annulus flow at 0.6 m/s at a drop dp6 (viscosity at
        T_0), the largest area sat times the area there."""
        g = self.g
        Q6 = g["A_a"] * 0.6
        Qb, Ql, _ = self._flows(dp6, g["mu0"], 0.0, 0.0, 0.0)
        Qneed = max(Q6 - Qb - Ql, 0.1 * Q6)
        # area from the turbulent law, then the laminar term corrected by
        # bisection on the area
        lo, hi = 1e-9, 1e-3
        for _ in range(60):
            A = math.sqrt(lo * hi)
            h = A / (math.pi * 20e-3)
            al = 12 * g["mu0"] * g["L_land"] / (math.pi * 20e-3 * h ** 3)
            bt = g["rho"] / (2 * (g["Cd_v"] * A) ** 2)
            if two_term_flow(dp6, al, bt) < Qneed:
                lo = A
            else:
                hi = A
        A_max = sat * A
        lin = A_max * math.atanh(A / A_max)
        return lin / softplus(dp6 - pcr, g["w_v"]), A_max

    def drive(self, t):
        g = self.g
        w = self.omega
        return g["X"] * math.sin(w * t), g["X"] * w * math.cos(w * t)

    def gas_volume(self, p, T):
        g = self.g
        th = (T + 273.15) / (g["T0"] + 273.15) if g["thermal"] else 1.0
        return g["V_g0"] * (th * g["p_g0"] / p) ** (1 / g["n_gas"])

    def forces(self, z, x, xd):
        """Damper force on the rod (in +x, from the dyno's side) and the
        friction part, at states z, rod position x and velocity xd."""
        g = self.g
        p_r, p_c = z[0], z[1]
        F_f0 = (g["F_s0"] + g["f_sp"] * max(p_r - P_ATM, 0.0)) * z[4] + g["c_s"] * xd
        F_f1 = g["Fc"] * z[5]
        F = p_r * g["A_a"] + P_ATM * g["A_r"] - p_c * g["A_p"] + F_f0 + F_f1
        return F, F_f0 + F_f1

    def rhs(self, t, z):
        g = self.g
        p_r, p_c, a_r, a_c = z[0], z[1], z[2], z[3]
        s0, s1, G_r, G_c, T = z[4], z[5], z[6], z[7], z[8]
        xa, va = self.drive(t)
        if g["compliance"]:
            x, xd = z[11], z[12]
        else:
            x, xd = xa, va
        mu = self.mu(T) if g["thermal"] else g["mu0"]
        dp = p_r - p_c
        Qb, Ql, Qv = self._flows(dp, mu, a_r, a_c, -xd)
        Q = Qb + Ql + Qv
        # mass flow (liquid volume at 1 atm) from the upstream's state
        mdot = Q / self.v(p_r if Q >= 0 else p_c)
        # rebound chamber: V_r = V_r0 - A_a x = m_r v(p_r) + G_r p_atm / p_r
        V_r = g["V_r0"] - g["A_a"] * x
        gas_r = G_r * P_ATM / p_r
        m_r = (V_r - gas_r) / self.v(p_r)
        dG_r = self._release(p_r, m_r, G_r)
        comp_r = -m_r * self.dv(p_r) + gas_r / p_r
        dp_r = (-g["A_a"] * xd + mdot * self.v(p_r) - dG_r * P_ATM / p_r) / (-comp_r)
        # compression chamber + gas: V_b = V_c0 + V_g0 + A_p x
        V_b = g["V_c0"] + g["V_g0"] + g["A_p"] * x
        Vg = self.gas_volume(p_c, T)
        gas_c = G_c * P_ATM / p_c
        m_c = (V_b - Vg - gas_c) / self.v(p_c)
        dG_c = self._release(p_c, m_c, G_c)
        comp_c = -m_c * self.dv(p_c) + Vg / (g["n_gas"] * p_c) + gas_c / p_c
        P_d = dp * Q
        F, F_f = self.forces(z, x, xd)
        P_f = F_f * xd
        # gas coming out of solution below the release pressure, or
        # dissolving above it, dissipates p_atm dG ln(p_rel / p) (chemical
        # potential of the dissolved gas is that of gas at p_rel)
        P_g = -P_ATM * (dG_r * math.log(p_r / g["p_rel"]) + dG_c * math.log(p_c / g["p_rel"]))
        P_tot = P_d + P_f + P_g
        if g["thermal"]:
            dT = (P_tot + self.heater(t, T) - g["G_th"] * (T - g["T0"])) / g["C_th"]
            dVg_T = Vg / (g["n_gas"] * (T + 273.15)) * dT
        else:
            dT = 0.0
            dVg_T = 0.0
        dp_c = -(g["A_p"] * xd - mdot * self.v(p_c) - dG_c * P_ATM / p_c - dVg_T) / comp_c
        # valves: opening areas lag their quasi-static values
        a_r_ss = self._valve_area(dp, g["pcr_r"], g["slope_r"], g["A_max_r"])
        a_c_ss = self._valve_area(-dp, g["pcr_c"], g["slope_c"], g["A_max_c"])
        da_r = (a_r_ss - a_r) / (g["tau_o"] if a_r_ss > a_r else g["tau_c"])
        da_c = (a_c_ss - a_c) / (g["tau_o"] if a_c_ss > a_c else g["tau_c"])
        vv = sabs(xd, 1e-6)
        ds0 = (xd - vv * s0) / g["d_s0"]
        ds1 = (xd - vv * s1) / g["d_s1"] if g["Fc"] > 0 else 0.0
        dTm = (T - z[9]) / g["tau_T"]
        out = [dp_r, dp_c, da_r, da_c, ds0, ds1, dG_r, dG_c, dT, dTm, P_tot, 0.0, 0.0]
        if g["compliance"]:
            Fs = g["k_s"] * (xa - x) + g["c_ser"] * (va - xd)
            out[11] = xd
            out[12] = (Fs - F) / g["m_rod"]
        return out

    def _release(self, p, m, G):
        g = self.g
        w = 0.01 * g["p_rel"]
        out = g["k_rel"] * m * splus(g["p_rel"] - p, w) / P_ATM
        back = g["k_abs"] * G * splus(p - g["p_rel"], w) / P_ATM
        return out - back

    def gas_free_energy(self, z):
        """Free energy of the released gas relative to dissolved at p_rel."""
        g = self.g
        return sum(G * P_ATM * (math.log(p / g["p_rel"]) - 1.0)
                   for G, p in ((z[6], z[0]), (z[7], z[1])))

    def masses(self, z, x):
        g = self.g
        p_r, p_c, G_r, G_c, T = z[0], z[1], z[6], z[7], z[8]
        m_r = (g["V_r0"] - g["A_a"] * x - G_r * P_ATM / p_r) / self.v(p_r)
        m_c = (g["V_c0"] + g["V_g0"] + g["A_p"] * x - self.gas_volume(p_c, T)
               - G_c * P_ATM / p_c) / self.v(p_c)
        return m_r, m_c

    def simulate(self, vpk, cycles):
        t0 = time.time()
        r = self._simulate(vpk, cycles)
        self.timing.append((vpk, cycles, time.time() - t0))
        return r

    def _simulate(self, vpk, cycles):
        g = self.g
        self.omega = vpk / g["X"]
        period = 2 * math.pi / self.omega
        t_end = cycles * period
        n = int(math.floor(t_end / 1e-3 + 1e-9)) + 1
        t_out = np.arange(n) * 1e-3
        z0 = [g["p_g0"], g["p_g0"], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, g["T0"], g["T0"],
              0.0, 0.0, 0.0]
        if g["compliance"]:
            # the series spring carries the static (gas) force at the start
            F0, _ = self.forces(z0, 0.0, 0.0)
            z0[11] = -F0 / g["k_s"]
        atol = [1.0, 1.0, 1e-12, 1e-12, 1e-6, 1e-6, 1e-12, 1e-12, 1e-6, 1e-6,
                1e-4, 1e-9, 1e-7]
        sol = solve_ivp(self.rhs, (0.0, t_out[-1]), z0, method="LSODA",
                        t_eval=t_out, rtol=1e-7, atol=atol,
                        max_step=period / 200)
        if not sol.success:
            raise RuntimeError("dyno integration failed: " + sol.message)
        Z = sol.y
        xa = g["X"] * np.sin(self.omega * t_out)
        va = g["X"] * self.omega * np.cos(self.omega * t_out)
        if g["compliance"]:
            x, xd = Z[11], Z[12]
            F = g["k_s"] * (xa - x) + g["c_ser"] * (va - xd)
        else:
            F = np.array([self.forces(Z[:, j], xa[j], va[j])[0] for j in range(n)])
        return t_out, xa, F, Z

    def heater(self, t, T):
        """External heat flow (a temperature-controlled jacket on the tube
        that heats, or cools when the damper's own power would overshoot,
        following a warm-up program): feed-forward of the program's heat
        demand less the damper's own mean power, plus a proportional term."""
        g = self.g
        if g["heat_K"] is None:
            return 0.0
        te = g["heat_tend"]
        e3 = 1 - math.exp(-3.0)
        Tt = g["T0"] + g["heat_K"] * (1 - math.exp(-3.0 * t / te)) / e3
        dTt = g["heat_K"] * 3.0 / te * math.exp(-3.0 * t / te) / e3
        P = g["C_th"] * dTt + g["G_th"] * (Tt - g["T0"]) - g["heat_Pd"]
        return P + 30.0 * (Tt - T)

    def heat_setup(self, vpk, cycles):
        """The heater's program: opts.heat kelvin over the file; the damper's
        mean power from a one-cycle isothermal run."""
        g = self.g
        th = g["thermal"]
        g["thermal"] = False
        g["heat_K"] = None
        t, x, F, Z = self.simulate(vpk, 1)
        g["thermal"] = th
        g["heat_Pd"] = Z[10][-1] / t[-1]
        g["heat_tend"] = cycles * 2 * math.pi * g["X"] / vpk
        g["heat_K"] = self.opts["heat"]

    def write(self, outdir, files_seed):
        g = self.g
        res = []
        cycles = self.opts["cycles"]
        for i, vpk in enumerate((0.2, 0.4, 0.6), start=1):
            if self.opts["heat"] is not None:
                self.heat_setup(vpk, cycles)
            t, x, F, Z = self.simulate(vpk, cycles)
            rng = np.random.default_rng([files_seed, 100 + i])
            xm = x + g["x_noise"] * rng.standard_normal(len(t))
            Fm = F + g["F_off"] + g["F_noise"] * rng.standard_normal(len(t))
            Tm = Z[9] + g["T_noise"] * rng.standard_normal(len(t))
            with open(os.path.join(outdir, "data_%d.csv" % i), "w") as f:
                temp = self.opts["temperature"]
                f.write("time,x [mm],F [N]" + (",T [degC]" if temp else "") + "\n")
                for j in range(len(t)):
                    f.write("%.6g,%.6f,%.4f" % (t[j], xm[j] * 1e3, Fm[j]))
                    f.write(",%.3f\n" % Tm[j] if temp else "\n")
            res.append((t, x, F, Z))
        # what the damper's drawing says, as a user would know it: bore and
        # rod to 0.1 mm, the oil and gas volumes at mid-stroke to 1 cm^3
        # (SI), and the gas charge as filled (absolute, to 0.5 bar); nothing
        # of the valves, the seals or the oil
        with open(os.path.join(outdir, "spec.txt"), "w") as f:
            f.write("gas_charge %.6g\n" % (round(g["p_g0"] / 0.5e5) * 0.5e5))
            f.write("bore %.4f\nrod %.4f\n" % (round(g["D"] * 1e4) / 1e4,
                                               round(g["d"] * 1e4) / 1e4))
            for k, name in (("V_r0", "rebound_volume"),
                            ("V_c0", "compression_volume"),
                            ("V_g0", "gas_volume")):
                f.write("%s %.6g\n" % (name, round(g[k] * 1e6) / 1e6))
        return res

    def truth(self, res):
        g = self.g
        lines = []
        for e in self.effects:
            if e == "seal_friction":
                lines.append("seal_friction seal_friction.Fc %.6g" % g["Fc"])
            elif e == "compressibility":
                lines.append("compressibility compressibility.x_air %.6g" % g["x_air"])
            elif e == "gas_release":
                lines.append("gas_release gas_release.p_rel %.6g" % g["p_rel"])
            elif e == "thermal":
                lines.append("thermal thermal.C %.6g" % g["C_th"])
            elif e == "compliance":
                lines.append("compliance compliance.k %.6g" % g["k_s"])
        return lines


# -------------------------------------------------------------------- main

def parse(argv):
    if len(argv) < 5:
        sys.stderr.write(__doc__)
        sys.exit(2)
    kind, effects, seed, outdir = argv[1], argv[2], int(argv[3]), argv[4]
    opts = {"temperature": False, "cycles": 3, "heat": None}
    i = 5
    while i < len(argv):
        a = argv[i]
        if a == "--temperature":
            opts["temperature"] = True
        elif a == "--cycles":
            i += 1
            opts["cycles"] = int(argv[i])
        elif a == "--heat":
            i += 1
            opts["heat"] = float(argv[i])
        else:
            sys.exit("gen.py: unknown option " + a)
        i += 1
    # the gas release was called cavitation (as the vapour candidate is)
    eff = [] if effects == "none" else [
        "gas_release" if e == "cavitation" else e for e in effects.split("+")]
    allowed = BENCH_EFFECTS if kind == "bench" else DYNO_EFFECTS if kind == "dyno" else None
    if allowed is None:
        sys.exit("gen.py: KIND is bench or dyno")
    if opts["heat"] is not None and (kind != "dyno" or "thermal" not in eff):
        sys.exit("gen.py: --heat needs a dyno with the thermal effect")
    for e in eff:
        if e not in allowed:
            sys.exit("gen.py: effect '%s' does not exist on the %s" % (e, kind))
    if len(eff) > 2 or len(set(eff)) != len(eff):
        sys.exit("gen.py: at most two different effects")
    return kind, eff, seed, outdir, opts


def main(argv):
    kind, eff, seed, outdir, opts = parse(argv)
    os.makedirs(outdir, exist_ok=True)
    rng = np.random.default_rng(seed)
    if kind == "bench":
        dev = Bench(rng, eff)
    else:
        dev = Dyno(rng, eff, opts)
    res = dev.write(outdir, seed)
    lines = dev.truth(res)
    with open(os.path.join(outdir, "truth.txt"), "w") as f:
        f.write("\n".join(lines or ["none - -"]) + "\n")
    return dev, res


if __name__ == "__main__":
    main(sys.argv)
