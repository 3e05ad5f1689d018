#!/bin/sh
# Synthetic "measured" data with one hidden effect, for the diagnosis
# tests: gen.sh DAMPER EFFECT SEED OUTDIR [bench|dyno]
#
# The truth is the baseline (examples/diagnose/bench.yaml or dyno.yaml)
# changed by hand here, independently of the candidate extensions that
# damper diagnose builds, with the effect's strength drawn from a
# physical range by the seed. The data then get what a test rig adds:
# white measurement noise, a small sensor offset, and on the bench a
# short flow disturbance when the pump switches near 15 l/min. Columns are
# written in lab units (l/min, bar) to exercise the unit handling.
# Writes OUTDIR/data_1.csv .. data_3.csv and OUTDIR/truth.txt
# ("effect PARAM VALUE", the value as damper diagnose reports it).
set -eu
damper=$1 effect=$2 seed=$3 out=$4 kind=${5:-}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
if [ -z "$kind" ]; then
  case $effect in
  disc_friction) kind=bench ;;
  seal_friction | cavitation | thermal) kind=dyno ;;
  *) kind=bench ;;
  esac
fi
mkdir -p "$out"
# uniform draws in [0, 1) from the seed: strength, offset, noise phases
r() { awk -v s="$seed" -v k="$1" 'BEGIN { srand(s * 7919 + k); print rand() }'; }
u1=$(r 1)
u2=$(r 2)
lerp() { awk -v a="$1" -v b="$2" -v u="$3" 'BEGIN { printf "%.6g", a + (b - a) * u }'; }
loglerp() { awk -v a="$1" -v b="$2" -v u="$3" 'BEGIN { printf "%.6g", exp(log(a) + (log(b) - log(a)) * u) }'; }

base="$root/examples/diagnose/$kind.yaml"
truth="$out/truth.yaml"
printf 'extends: "%s"\n' "$base" >"$truth"
case $kind/$effect in
bench/none)
  # another valve of the same design: the fit's parameters differ
  a=$(lerp 40 60 "$u1")
  printf 'components:\n  valve: {A_port: %s mm^2, h_pre: 0.18 mm}\n' "$a" >>"$truth"
  echo "none - -" >"$out/truth.txt"
  ;;
bench/disc_friction)
  mu=$(lerp 0.12 0.35 "$u1")
  printf 'components:\n  valve: {mu_f: %s}\n' "$mu" >>"$truth"
  echo "disc_friction disc_friction.mu_f $mu" >"$out/truth.txt"
  ;;
bench/compressibility)
  # oil with entrained air in 150 cm^3 of hose between pump and valve
  k=$(loglerp 1.5e8 6e8 "$u1")
  cat >>"$truth" <<EOT
components:
  hose: {type: chamber, V: 150 cm^3, K: $k, p0: 1 bar}
connections:
  inlet: [pump.a, valve.a, rig.a, leak.a, hose.a]
EOT
  # the candidate gives the baseline's 100 cm^3 of rig oil (1.5 GPa) a bulk
  # modulus of its own: the one with the same total compliance
  echo "compressibility compressibility.K $(awk -v k="$k" 'BEGIN { printf "%.6g", 1e-4 / (1e-4 / 1.5e9 + 1.5e-4 / k) }')" >"$out/truth.txt"
  ;;
dyno/none)
  d=$(lerp 1.3 1.7 "$u1")
  printf 'components:\n  bleed: {D_b: %s mm}\n' "$d" >>"$truth"
  echo "none - -" >"$out/truth.txt"
  ;;
dyno/seal_friction)
  # a piston band rubbing on the tube: Coulomb friction between rod and
  # body, on top of the rod seal the baseline knows
  fc=$(lerp 40 150 "$u1")
  cat >>"$truth" <<EOT
components:
  piston_band: {type: seal_friction, model: 0, Fc: $fc, Fs: $fc, sigma2: 0}
connections:
  rod:   [dyno.a, rebound.x, comp_p.x, leakage.x_piston, rod_seal.a, piston_band.a]
  fixed: [body.a, leakage.x_wall, rod_seal.b, piston_band.b]
EOT
  echo "seal_friction seal_friction.Fc $fc" >"$out/truth.txt"
  ;;
dyno/cavitation)
  # gas dissolved in the oil comes out below its release pressure (the
  # fastest stroke takes the baseline's rebound chamber down to 0.2 bar;
  # the oil law keeps it below the 1 atm reference of its free air)
  pv=$(lerp 0.5 0.95 "$u1")
  cat >>"$truth" <<EOT
components:
  rebound: {p_vap: $pv bar}
  comp_p: {p_vap: $pv bar}
  comp_f: {p_vap: $pv bar}
EOT
  echo "cavitation cavitation.p_vap $(awk -v p="$pv" 'BEGIN { printf "%.6g", p * 1e5 }')" >"$out/truth.txt"
  ;;
dyno/thermal)
  # the oil and tube warm with the damping power; ambient and start at the
  # restrictions' reference 25 C, so the first instant is the baseline
  c=$(loglerp 40 150 "$u1")
  cat >>"$truth" <<EOT
components:
  rebound_stack: {type: shim_stack_thermal}
  compression_stack: {type: shim_stack_thermal}
  bleed: {type: bleed_thermal}
  leakage: {type: annular_leakage_thermal}
  passage: {type: laminar_restriction_thermal}
  oil_mass: {type: heat_capacity, C: $c J/K, T0: 25 degC}
  tube_air: {type: thermal_conductance, G: 2 W/K}
  air: {type: temperature_source, T: 25 degC}
connections:
  oil_T: [rebound_stack.heat, compression_stack.heat, bleed.heat, leakage.heat, passage.heat, oil_mass.a, tube_air.a]
  air_T: [tube_air.b, air.a]
EOT
  echo "thermal thermal.C $c" >"$out/truth.txt"
  ;;
dyno/compressibility)
  x=$(lerp 0.01 0.04 "$u1")
  cat >>"$truth" <<EOT
components:
  rebound: {x_air: $x}
  comp_p: {x_air: $x}
  comp_f: {x_air: $x}
EOT
  echo "compressibility compressibility.x_air $x" >"$out/truth.txt"
  ;;
*)
  echo "gen.sh: no truth for effect '$effect' on the $kind" >&2
  exit 2
  ;;
esac

# three tests per damper: three ramp rates on the bench, three peak
# velocities on the dyno (25 mm stroke, 3 cycles)
off=$(lerp -1 1 "$u2")
for i in 1 2 3; do
  raw="$out/raw_$i.csv"
  if [ "$kind" = bench ]; then
    tr=$(echo "$i" | awk '{ print ($1 == 1) ? 2 : ($1 == 2) ? 1 : 0.5 }')
    # pump switch: a 1 l/min dip over 40 ms as the flow passes 15 l/min
    q="{type: table, points: [[0, 0], [$(lerp 0 "$tr" 0.49) s, 14.7 l/min], [$(lerp 0 "$tr" 0.5) s, 14 l/min], [$(lerp 0 "$tr" 0.52) s, 15.6 l/min], [$tr s, 30 l/min], [$(awk -v t="$tr" 'BEGIN { print 2 * t }') s, 0]]}"
    "$damper" run "$truth" --set "pump.Q=$q" --set "solver.t_end=$(awk -v t="$tr" 'BEGIN { print 2 * t }')" \
      --set solver.dt_out=0.002 -q -o "$raw"
    awk -F, -v s="$seed$i" -v off="$off" 'BEGIN { srand(s); print "time,Q [l/min],dp [bar]" }
      NR > 1 { u = rand(); v = rand(); n = sqrt(-2 * log(1 - u)) * cos(6.283185307 * v)
               printf "%s,%.6f,%.6f\n", $1, $2 * 60000, ($3 + 0.15e5 * n) / 1e5 + 0.3 * off }' "$raw" >"$out/data_$i.csv"
  else
    v=$(echo "$i" | awk '{ print ($1 == 1) ? 0.2 : ($1 == 2) ? 0.4 : 0.6 }')
    f=$(awk -v v="$v" 'BEGIN { printf "%.6g", v / (2 * 3.14159265358979 * 0.025) }')
    "$damper" run "$truth" --set "dyno.x={type: sine, amplitude: 25 mm, frequency: $f}" \
      --set "solver.t_end=$(awk -v f="$f" 'BEGIN { print 3 / f }')" --set solver.dt_out=0.001 -q -o "$raw"
    awk -F, -v s="$seed$i" -v off="$off" 'BEGIN { srand(s); print "time,x [mm],F [N]" }
      NR > 1 { u = rand(); v = rand(); n = sqrt(-2 * log(1 - u)) * cos(6.283185307 * v)
               printf "%s,%.6f,%.4f\n", $1, $2 * 1000, $3 + 5 * n + 15 * off }' "$raw" >"$out/data_$i.csv"
  fi
  rm -f "$raw"
done
