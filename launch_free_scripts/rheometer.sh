#!/usr/bin/env bash
# The virtual rheometer (docs/rheology.md): installs what is missing, builds, and runs
# sfrscc_rheometer, one run after the other:
#   reference   the shipped scenario (scenarios/rheometer.yaml) as it is;
#   calibrate   the rows of the concrete rheology map: the reference mix with raw contact laws (the
#               paste bridge's yield stress B and the element-element normal dashpot C_n; the
#               sliders' bond_s 1.97e-3 N and the shear dashpot C_s 0.545 N s/m shared), each read
#               back by the rheometer, written as the calibration table (default
#               src/sim/concrete_rheology_map.csv, compiled in; rebuild after it changes);
#   grid        the acceptance grid of stated concrete rheologies (contact.concrete_yield_stress_Pa
#               15/35/80 Pa x contact.concrete_plastic_viscosity_Pa_s 30/60/120 Pa s, through the
#               map), with the readback table (ratios; acceptance +-20 % and +-30 %).
# usage: launch_free_scripts/rheometer.sh [--out DIR] [--threads N] [--only reference|calibrate|grid]
#        [--reduced-cell N] [--tau0 "15 35 80"] [--mu-p "30 60 120"] [--rows "B:CN ..."]
#        [--table FILE] [--from-runs "DIR ..."] [--fibres]
# --from-runs: calibrate writes the table from these earlier runs' folders (raw-mode runs of the
# map's protocol) instead of running the rows.
# calibrate and grid use the map's protocol: normal stresses 100/300 Pa, shear rates
# 2/1/0.5 1/s, 5 strain units per point after 1 of transient (PROTOCOL below). Without --only,
# all three run in that order. Cost on one core: a 5 D cell 2-4 min per run, a 10 D cell
# (--reduced-cell 0) about ten times that.
set -eo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
out="$SFRSCC_SRC/out/rheometer"
threads=1
only=""
taus="15 35 80"
mus="30 60 120"
fibres=false
from_runs=""
reduced=5
table="$SFRSCC_SRC/src/sim/concrete_rheology_map.csv"
# The rows of the map: the sliders at the Love-Weber estimates of tau0 15 Pa, mu_p 120 Pa s for
# this mix (bond_s 1.967e-3 N, C_s 0.5449 N s/m), shared; the controls B (the bridge's yield
# stress: its attraction F_B1 is proportional to it) and C_n over the rows, B:C_n.
bond_s=0.001967314384993616
c_s=0.5448549422543614
rows="15:2.5 15:5 15:10 750:2.5 750:5 750:10 1500:2.5 1500:5 1500:10"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --reduced-cell) reduced="$2"; shift 2 ;;
    --tau0) taus="$2"; shift 2 ;;
    --mu-p) mus="$2"; shift 2 ;;
    --rows) rows="$2"; shift 2 ;;
    --table) table="$2"; shift 2 ;;
    --from-runs) from_runs="$2"; shift 2 ;;
    --fibres) fibres=true; shift ;;
    -h|--help) sed -n 2,21p "$0"; exit 0 ;;
    *) echo "rheometer.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
case "$only" in ""|reference|calibrate|grid) ;; *) echo "rheometer.sh: --only $only: reference, calibrate or grid" >&2; exit 2 ;; esac
prepare
exe="$(sfrscc_exe sfrscc_rheometer)"
base="$SFRSCC_SRC/launch_free_scripts/scenarios/rheometer.yaml"
mkdir -p "$out"
cell_args=()
[[ "$reduced" != "0" ]] && cell_args=(--reduced-cell "$reduced")
# scenario TAG MODE A B: the base scenario with its contact inputs replaced. MODE raw: the bridge's
# yield stress A and the element-element C_n B (bond_s and C_s as above on the element-element and
# element-formwork shear laws, the cohesive cap); concrete: the stated concrete yield stress A and plastic viscosity B;
# reference: as shipped. calibrate and grid get the map's protocol.
scenario() {
  /usr/bin/python3 - "$base" "$out/rheometer_$1.yaml" "$@" "$fibres" "$bond_s" "$c_s" <<'PY'
import re, sys
src, dst, tag, mode, a, b, fibres, bond, c_s = sys.argv[1:10]
s = open(src).read()
def sub(pattern, repl):
    global s
    s, n = re.subn(pattern, repl, s, count=1, flags=re.M)
    if n != 1: sys.exit(f"rheometer.sh: {src} has no line matching {pattern!r}")
sub(r"^name: .*$", f"name: rheometer_{tag}")
sub(r"^  fibres: *[a-z]+", f"  fibres: {fibres}")
if mode != "reference":
    sub(r"^  normal_stresses_Pa:.*$", "  normal_stresses_Pa: [100, 300]   # PROTOCOL of the concrete rheology map")
    sub(r"^  shear_rates_1_per_s:.*$", "  shear_rates_1_per_s: [2, 1, 0.5]")
    sub(r"^  strain_per_point:.*$", "  strain_per_point: 5")
    sub(r"^  transient_strain:.*$", "  transient_strain: 1")
    sub(r"^  paste_yield_stress_Pa:.*\n", "")
    sub(r"^  plastic_viscosity_Pa_s:.*\n", "")
if mode == "raw":
    sub(r"^  ball_ball: \{kelvin: \{k_n_N_per_m: ([0-9.eE+-]+), c_n_N_s_per_m: [0-9.eE+-]+\}\}",
        "  cohesive_shear_cap: true\n"
        f"  tangential_ball_ball: {{bond_s_N: {bond}, c_s_N_s_per_m: {c_s}}}\n"
        f"  tangential_ball_wall: {{bond_s_N: {bond}, c_s_N_s_per_m: {c_s}}}\n"
        f"  ball_ball: {{bridge_yield_stress_Pa: {a}, kelvin: {{k_n_N_per_m: \\1, c_n_N_s_per_m: {b}}}}}")
elif mode == "concrete":
    sub(r"^contact:.*$", f"contact:\n  concrete_yield_stress_Pa: {a}\n  concrete_plastic_viscosity_Pa_s: {b}")
open(dst, "w").write(s)
PY
}
runs=()
run_one() {  # TAG MODE A B
  scenario "$@"
  OMP_NUM_THREADS="$threads" "$exe" --scenario "$out/rheometer_$1.yaml" --out "$out/$1" --threads "$threads" \
    "${cell_args[@]}" --force 2> >(tee "$out/$1.stderr" >&2) || return $?
  runs+=("$out/$1")
}
if [[ -z "$only" || "$only" == reference ]]; then run_one reference reference 0 0; fi
if [[ -z "$only" || "$only" == calibrate ]]; then
  cal=()
  if [[ -n "$from_runs" ]]; then
    read -r -a cal <<< "$from_runs"
  else
    for row in $rows; do
      run_one "map_bridge_${row%%:*}_cn_${row##*:}" raw "${row%%:*}" "${row##*:}"
      cal+=("$out/map_bridge_${row%%:*}_cn_${row##*:}")
    done
  fi
  /usr/bin/python3 - "$table" "$reduced" "$(git -C "$SFRSCC_SRC" describe --always --dirty 2>/dev/null || echo unknown)" \
    "$exe" "${from_runs:+from-runs}" "${cal[@]}" <<'PY'
import json, subprocess, sys, datetime
table, reduced, rev, exe, origin = sys.argv[1:6]
lines = []
for d in sys.argv[6:]:
    r = json.load(open(d + "/rheometer.json"))
    i = r["flow_curve"]["inputs"]
    # The readback of the program that writes the table (the same as the run's own when built alike).
    rb = json.loads(subprocess.run([exe, "--readback-of", d], check=True, capture_output=True, text=True).stdout)
    if "cohesive_shear_cap" not in i:  # a run of a program that did not report it: its scenario says
        import os, re
        head, tag = os.path.split(d)
        for y in (os.path.join(head, "rheometer_" + tag + ".yaml"), d + ".yaml"):
            if os.path.exists(y):
                i["cohesive_shear_cap"] = 1 if re.search(r"^  cohesive_shear_cap: *true", open(y).read(), re.M) else 0
                break
    if not rb["valid"]: sys.exit(f"rheometer.sh: {d}: no valid readback")
    lines.append(f"{i['bond_s_N']:.10g},{i['c_s_N_s_per_m']:.10g},{i['c_n_N_s_per_m']:.10g},{i['bridge_yield_stress_Pa']:.10g},"
                 f"{int(i['cohesive_shear_cap'])},{rb['yield_stress_Pa']:.4f},{rb['yield_stress_se_Pa']:.4f},{rb['pressure_slope']:.4f},"
                 f"{rb['plastic_viscosity_Pa_s']:.4f},{rb['plastic_viscosity_se_Pa_s']:.4f},{rb['steady_points']},{rb['points']},"
                 f"{r['cell']['width_m']:.5f},{r['wall_slip_max_fraction_of_V']:.3f}")
cell = f"reduced {reduced} D x {reduced} D" if reduced != "0" else "the scenario's cell"
with open(table, "w") as f:
    f.write(f"""# The concrete rheology map's calibration table (src/sim/concrete_rheology_map.h, docs/rheology.md).
# Generated by launch_free_scripts/rheometer.sh --only calibrate on {datetime.date.today()} (program {rev}):
# sfrscc_rheometer on launch_free_scripts/scenarios/rheometer.yaml (the reference mix's elements, no fibres,
# seed 1, {cell}), normal stresses 100/300 Pa, shear rates 2/1/0.5 1/s, 5 strain units per point after 1
# of transient; per row the paste bridge's yield stress and the element-element normal dashpot C_n (the rest as
# the scenario, the sliders' bond_s and shear dashpot C_s shared, the cohesive Coulomb cap) and the readback
# of analysis::read_concrete_rheology (yield stress c, pressure slope m, plastic viscosity mu_p, errors).
{"# Tabulated with --from-runs from runs of these scenarios made beforehand (same protocol and cell); the" + chr(10) +
 "# readback is the tabulating program's (sfrscc_rheometer --readback-of)." + chr(10) if origin else ""}bond_s_N,c_s_N_s_per_m,c_n_N_s_per_m,bridge_yield_stress_Pa,cohesive_shear_cap,yield_stress_Pa,yield_stress_se_Pa,pressure_slope,plastic_viscosity_Pa_s,plastic_viscosity_se_Pa_s,steady_points,points,cell_width_m,wall_slip_max_fraction_of_V
""")
    f.write("\n".join(lines) + "\n")
print("calibration table: " + table + " (rebuild the programs to use it)")
PY
fi
if [[ -z "$only" || "$only" == grid ]]; then
  [[ -z "$only" ]] && prepare sfrscc_rheometer  # the new table compiled in
  grid=()
  for tau in $taus; do
    for mu in $mus; do
      # A stated pair the map refuses (outside its table, or an unresolved table) is listed as refused.
      if run_one "tau0_${tau}_mu_${mu}" concrete "$tau" "$mu"; then grid+=("$out/tau0_${tau}_mu_${mu}")
      else grid+=("refused:$tau:$mu:$(tail -n 1 "$out/tau0_${tau}_mu_${mu}.stderr")"); fi
    done
  done
  /usr/bin/python3 - "$out/readback.csv" "${grid[@]}" <<'PY'
import csv, json, sys
rows = []
refused = [a for a in sys.argv[2:] if a.startswith("refused:")]
for a in refused:
    _, t, m, why = a.split(":", 3)
    print(f"tau0 {t} Pa, mu_p {m} Pa s: refused: {why}")
    rows.append([f"rheometer_tau0_{t}_mu_{m}", t, "", "", "", m, "", "", "", "", "", "", "", "refused"])
sys.argv[2:] = [a for a in sys.argv[2:] if not a.startswith("refused:")]
print(f"{'run':<28}{'tau0 in':>9}{'c read':>9}{'+-':>6}{'ratio':>7}{'mu_p in':>9}{'mu read':>9}{'+-':>6}{'ratio':>7}{'dtau/dsn':>9}{'steady':>8}{'ok':>4}")
for d in sys.argv[2:]:
    r = json.load(open(d + "/rheometer.json"))
    rb = r["readback"]
    st = rb["stated"]
    t_in, m_in = st["concrete_yield_stress_Pa"], st["concrete_plastic_viscosity_Pa_s"]
    print(f"{r['scenario']:<28}{t_in:>9.1f}{rb['yield_stress_Pa']:>9.1f}{rb['yield_stress_se_Pa']:>6.1f}{rb['yield_stress_ratio']:>7.2f}"
          f"{m_in:>9.1f}{rb['plastic_viscosity_Pa_s']:>9.1f}{rb['plastic_viscosity_se_Pa_s']:>6.1f}{rb['plastic_viscosity_ratio']:>7.2f}"
          f"{rb['pressure_slope']:>9.3f}{rb['steady_points']:>4}/{rb['points']:<3}{'yes' if rb['within_tolerance'] else 'no':>4}")
    rows.append([r["scenario"], t_in, rb["yield_stress_Pa"], rb["yield_stress_se_Pa"], rb["yield_stress_ratio"], m_in,
                 rb["plastic_viscosity_Pa_s"], rb["plastic_viscosity_se_Pa_s"], rb["plastic_viscosity_ratio"],
                 rb["pressure_slope"], rb["steady_points"], rb["points"], r["wall_slip_max_fraction_of_V"], rb["within_tolerance"]])
with open(sys.argv[1], "w", newline="") as out:
    w = csv.writer(out)
    w.writerow(["scenario", "concrete_yield_stress_Pa", "yield_stress_read_Pa", "yield_stress_se_Pa", "yield_stress_ratio",
                "concrete_plastic_viscosity_Pa_s", "plastic_viscosity_read_Pa_s", "plastic_viscosity_se_Pa_s",
                "plastic_viscosity_ratio", "pressure_slope", "steady_points", "points", "wall_slip_max_fraction_of_V",
                "within_tolerance"])
    w.writerows(rows)
print("acceptance: yield stress ratio 0.8-1.2, plastic viscosity ratio 0.7-1.3 (docs/rheology.md); table: " + sys.argv[1])
PY
fi
