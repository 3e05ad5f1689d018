# The monotube with a lost gas charge (2 bar instead of 14) and air coming
# out of the rebound chamber's oil (docs/components/gas_release.md). On
# the compression stroke the rebound chamber is fed through the
# compression stack and falls below the oil's saturation pressure (0.9
# bar: oil filled at the atmosphere); air comes out and dissolves back
# only slowly once the pressure is up again. At each reversal to rebound
# the piston first compresses that cushion: at 0.3 m/s the force of the
# last reversal (t = 1.44 s) reaches 200 N 45 ms after it, against 9 ms
# without release (--set rebound_gas.tau_rel=1e9s). The free air of the
# base model's oil is this type's gas here, so the rebound chamber's x_air
# is 0.
extends: ../monotube.yaml
name: monotube_gas_release
components:
  rebound: {p0: 2 bar, x_air: 0}
  comp_p: {p0: 2 bar}
  comp_f: {p0: 2 bar}
  gas: {p0: 2 bar}
  # V_l: the rebound chamber's V0; K, p_vap and p_ref as its oil
  rebound_gas: {type: gas_release, p_rel: 0.9 bar, V_l: 150 cm^3, tau_rel: 3 s, tau_abs: 5 s,
                K: 1.5 GPa, p_vap: 2 kPa}
connections:
  R: [rebound.a, rebound_gas.a, rebound_stack.a, compression_stack.b, bleed.a, leakage.a]
outputs: [dyno.a.x, dyno.v, dyno.F, rebound.p, comp_p.p, gas.p, rebound_gas.G,
          rebound_gas.Vg, rebound_gas.rate]
