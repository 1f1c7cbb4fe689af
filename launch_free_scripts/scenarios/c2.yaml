# Mix C2 of the reference paper: the 150 mm cube cast with 90 kg/m³ of 4D hooked-end steel
# fibres (Table 1). Keys, units and ranges: reference.yaml. Contact laws: the engine defaults
# (src/core/params.h), one parameter set for all three mixes (no mix-specific tuning).
name: c2
seed: 1
threads: 0

mix:                                # Table 1, kg/m³ (total ≈ 2,420)
  cement_kg_per_m3: 425
  sand_0_5_kg_per_m3: 1325
  sand_5_10_kg_per_m3: 150
  gravel_10_20_kg_per_m3: 250
  water_kg_per_m3: 200
  superplasticizer_kg_per_m3: 4.5
  activator_kg_per_m3: 6.75
  fibres_kg_per_m3: 90

gradation:                          # cores: gravel 10–20 mm and sand 5–10 mm, granite
  fractions:
    - {name: gravel, d_min_mm: 10, d_max_mm: 20, mix_component: gravel_10_20, density_kg_per_m3: 2650, distribution: mass_uniform}
    - {name: coarse_sand, d_min_mm: 5, d_max_mm: 10, mix_component: sand_5_10, density_kg_per_m3: 2650, distribution: mass_uniform}
  paste_layer_mm: 3.0
  scale_density_to_mix: true

fibre:                              # Table 2; hook shape: model.md §1 (three bends per end)
  shape: hooked_4d
  length_mm: 60
  diameter_mm: 0.75
  spheres: 131
  steel_density_kg_per_m3: 7850
  hook: {bend_angle_deg: 40, segments_mm: [2.2, 2.0, 1.8]}
  count_convention: straight_wire   # 1460 fibres in the cube
  count: auto

formwork:
  size_mm: [150, 150, 150]
  open_top: true

inlet:                              # central inlet above the mould (the paper's radial flow)
  centre_mm: [75, 75]
  height_mm: 300
  radius_mm: 25
  flow_rate_l_per_s: 1.0            # assumed (not given in the paper): the 3.375 L cube in ≈ 3.4 s
  pour_volume_l: auto
  schedule: []

time:
  dt_s: auto
  max_time_s: 10
  settle_kinetic_energy_J: 1.0e-5
  settle_hold_s: 0.5

output:
  snapshot_period_s: 0.1
  images: true
  image_size_px: 1024
  grid: [3, 3, 3]
  experimental: null  # held out: C2 is predicted, not calibrated (validation.md)
  xdmf: true
