# SPDX-License-Identifier: GPL-3.0-or-later
# SWIFT parameters for the fluid side-by-side (bench/swift/side_by_side.sh): SI units,
# 0 to 0.5 ms, Wendland C2 support 2.6 lattice spacings as rubble's (resolution_eta
# = 1.3 * 2 / 1.936492), C_CFL = 0.1 as SWIFT's planetary examples (rubble's C = 0.3
# is C_CFL = 0.094: docs/hydro.md, "The Courant criterion"), no snapshots in between.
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
  file_name:  ./swift_fluid_ic.hdf5
  periodic:   0
Scheduler:
  max_top_level_cells: 32
EoS:
  planetary_use_Til_basalt: 1
Restarts:
  enable: 0
