# Slump-flow test (EN 12350-8) of the reference mix (C1's matrix): sfrscc_slump reads this
# file (launch_free_scripts/slump.sh). Keys, units and ranges: reference.yaml. The contact laws
# are the engine defaults (src/core/params.h), the parameter set the casts use; the test
# itself has no fibres (the matrix's rheology), so the fibre keys and mix.fibres_kg_per_m3
# only set the mass that is NOT in the elements (the elements carry the non-fibre mass).
# formwork and inlet are required by every scenario but unused by sfrscc_slump.
name: slump_reference
seed: 1
threads: 1

mix:                                # Table 1, kg/m³
  activator_kg_per_m3: 5.85
  fibres_kg_per_m3: 60

gradation:                          # cores: gravel 10–20 mm and sand 5–10 mm, granite
  paste_layer_mm: 3.0
  scale_density_to_mix: true

formwork:                           # unused by sfrscc_slump
  size_mm: [150, 150, 150]
inlet:                              # unused by sfrscc_slump
  centre_mm: [75, 75]
  height_mm: 300
  radius_mm: 25
  flow_rate_l_per_s: 1.0

time:
  dt_s: auto
  max_time_s: 14                    # fill + lift + spread, simulated
  settle_kinetic_energy_J: 1.0e-4   # stopped: total kinetic energy below this (≈ 4 mm/s rms for 13 kg) ...
  settle_hold_s: 0.3                # ... for this long after the cone is off

output:
  snapshot_period_s: 0.25           # slump.h5: element snapshots of the spread
  experimental: null

slump_flow:                         # EN 12350-8 Abrams cone
  cone_base_diameter_mm: 200
  cone_top_diameter_mm: 100
  cone_height_mm: 300               # Ω = 5.498 L
  lift_time_s: 2                    # EN 12350-8: lifted in 1–3 s
  fill_settle_s: 1.5
  measure_diameter_mm: 500          # T500
