# A dyno's drawing as a user turns it into --set values (sourced):
#   eval "$(indep_drawing SPEC)"   sets "$@" to the list (to nothing
# without SPEC; a function cannot set its caller's "$@", so it prints the
# `set --` line).
# SPEC is the independent generator's spec.txt: the bore, the rod, the
# volumes at mid-stroke and the gas charge as filled. The compression oil
# is split between the piston's and the floating piston's walls (the latter
# 8 mm of bore); every chamber starts at the charge (the fit starts there).
indep_drawing() {
  [ -f "$1" ] || { echo "set --"; return 0; }
  awk '{ v[$1] = $2 } END { pi = 3.141592653589793
    Ap = pi * v["bore"]^2 / 4; Ar = pi * v["rod"]^2 / 4; Vf = Ap * 0.008
    printf "set -- --set rebound.A=%.6gm^2 --set rebound.V0=%.6gm^3", Ap - Ar, v["rebound_volume"]
    printf " --set comp_p.A=%.6gm^2 --set comp_p.V0=%.6gm^3", Ap, v["compression_volume"] - Vf
    printf " --set comp_f.A=%.6gm^2 --set comp_f.V0=%.6gm^3 --set gas.A=%.6gm^2", Ap, Vf, Ap
    printf " --set gas.V0=%.6gm^3 --set leakage.D=%.6gm", v["gas_volume"], v["bore"]
    for (i = split("rebound comp_p comp_f gas", c, " "); i > 0; i--)
      printf " --set %s.p0=%.6gPa", c[i], v["gas_charge"]
    printf "\n" }' "$1"
}
