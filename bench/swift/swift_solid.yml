# SPDX-License-Identifier: GPL-3.0-or-later
# SWIFT parameters for the strength + fracture side-by-side (planetary_mix_strength
# branch; bench/swift/side_by_side.sh): as swift_fluid.yml, the basalt of SWIFT's
# BasaltSphere example (Tillotson, rho0 = 2700, tension to -3.5 GPa; Benz-Asphaug
# yield and tensile damage), files copied from the SWIFT checkout by the script.
InternalUnitSystem:
  UnitMass_in_cgs:     1000
  UnitLength_in_cgs:   100
  UnitVelocity_in_cgs: 100
  UnitCurrent_in_cgs:  1
  UnitTemp_in_cgs:     1
TimeIntegration:
  time_begin: 0.
  time_end:   5e-4
  dt_min:     1e-12
  dt_max:     1e-4
Snapshots:
  basename:   snap
  time_first: 0.
  delta_time: 1.0
Statistics:
  delta_time: 1.0
SPH:
  resolution_eta:  1.3426     # support 2.6 spacings, rubble's eta 1.3 (support 2h)
  CFL_condition:   0.1
  h_max:           2.0
InitialConditions:
  file_name:  ./swift_solid_ic.hdf5
  periodic:   0
Scheduler:
  max_top_level_cells: 32
EoS:
  planetary_use_Til_custom_0: 1
  planetary_Til_custom_0_param_file: ./Til_basalt_eos_params.txt
  Til_custom_0_mat_params_file: ./Til_basalt_mat_params.yml
Restarts:
  enable: 0
