/* abi_layout.c - sizeof and offsetof of the public structs of dem.h, one per line
 * ("dem_stats 96", "dem_stats.time 8"): host_tests/test_python.py checks the ctypes
 * mirror (python/demkernel/_abi.py) against them. The field names are the mirror's
 * (dem_param_info.def is "default" there). */
#include <stddef.h>
#include <stdio.h>

#include "dem.h"

/* "T size" and "T.field offset", one line each. */
#define SIZE(T) printf(#T " %zu\n", sizeof(T))
#define FIELD(T, f) printf(#T "." #f " %zu\n", offsetof(T, f))

int main(void) {
  SIZE(dem_capacities);
  FIELD(dem_capacities, max_discs);
  FIELD(dem_capacities, max_pairs);
  FIELD(dem_capacities, max_cells);
  SIZE(dem_refusal);
  FIELD(dem_refusal, field);
  FIELD(dem_refusal, rule);
  SIZE(dem_param_info);
  FIELD(dem_param_info, key);
  FIELD(dem_param_info, field);
  FIELD(dem_param_info, group);
  FIELD(dem_param_info, type);
  FIELD(dem_param_info, offset);
  FIELD(dem_param_info, def);
  FIELD(dem_param_info, min);
  FIELD(dem_param_info, max);
  FIELD(dem_param_info, min_open);
  FIELD(dem_param_info, choices);
  FIELD(dem_param_info, follows);
  FIELD(dem_param_info, front_end);
  FIELD(dem_param_info, affects_results);
  FIELD(dem_param_info, help);
  SIZE(dem_disc_def);
  FIELD(dem_disc_def, x);
  FIELD(dem_disc_def, y);
  FIELD(dem_disc_def, r);
  FIELD(dem_disc_def, m);
  FIELD(dem_disc_def, inertia);
  FIELD(dem_disc_def, theta);
  FIELD(dem_disc_def, vx);
  FIELD(dem_disc_def, vy);
  FIELD(dem_disc_def, omega);
  SIZE(dem_disc_state);
  FIELD(dem_disc_state, x);
  FIELD(dem_disc_state, y);
  FIELD(dem_disc_state, theta);
  FIELD(dem_disc_state, vx);
  FIELD(dem_disc_state, vy);
  FIELD(dem_disc_state, omega);
  FIELD(dem_disc_state, ax);
  FIELD(dem_disc_state, ay);
  FIELD(dem_disc_state, alpha);
  FIELD(dem_disc_state, r);
  FIELD(dem_disc_state, m);
  FIELD(dem_disc_state, inertia);
  SIZE(dem_wall_state);
  FIELD(dem_wall_state, position);
  FIELD(dem_wall_state, ux);
  FIELD(dem_wall_state, uy);
  FIELD(dem_wall_state, fx);
  FIELD(dem_wall_state, fy);
  FIELD(dem_wall_state, present);
  SIZE(dem_rsa_def);
  FIELD(dem_rsa_def, r);
  FIELD(dem_rsa_def, m);
  FIELD(dem_rsa_def, inertia);
  FIELD(dem_rsa_def, max_failures);
  FIELD(dem_rsa_def, max_discs);
  FIELD(dem_rsa_def, radii);
  FIELD(dem_rsa_def, n_radii);
  FIELD(dem_rsa_def, density);
  SIZE(dem_drive_state);
  FIELD(dem_drive_state, belt_travel);
  FIELD(dem_drive_state, spring_end);
  FIELD(dem_drive_state, spring_stretch);
  FIELD(dem_drive_state, spring_force);
  FIELD(dem_drive_state, belt_velocity);
  FIELD(dem_drive_state, wall_velocity);
  FIELD(dem_drive_state, normal_load);
  FIELD(dem_drive_state, wall_mass);
  FIELD(dem_drive_state, n_glued_bottom);
  FIELD(dem_drive_state, n_glued_top);
  FIELD(dem_drive_state, n_released);
  SIZE(dem_stats);
  FIELD(dem_stats, step);
  FIELD(dem_stats, time);
  FIELD(dem_stats, phase);
  FIELD(dem_stats, n_discs);
  FIELD(dem_stats, n_contacts);
  FIELD(dem_stats, n_wall_contacts);
  FIELD(dem_stats, n_sliding);
  FIELD(dem_stats, n_pairs);
  FIELD(dem_stats, n_rebuilds);
  FIELD(dem_stats, kinetic_energy);
  FIELD(dem_stats, max_speed);
  FIELD(dem_stats, warnings);
  FIELD(dem_stats, first_warning_step);
  FIELD(dem_stats, deep_overlap_step);
  FIELD(dem_stats, rest_timeout_step);
  FIELD(dem_stats, n_rechecks);
  SIZE(dem_halt);
  FIELD(dem_halt, status);
  FIELD(dem_halt, step);
  FIELD(dem_halt, kind);
  FIELD(dem_halt, i);
  FIELD(dem_halt, j);
  FIELD(dem_halt, overlap);
  FIELD(dem_halt, ratio);
  FIELD(dem_halt, dt_max);
  FIELD(dem_halt, dt_max_radius);
  SIZE(dem_contact);
  FIELD(dem_contact, kind);
  FIELD(dem_contact, i);
  FIELD(dem_contact, j);
  FIELD(dem_contact, cx);
  FIELD(dem_contact, cy);
  FIELD(dem_contact, nx);
  FIELD(dem_contact, ny);
  FIELD(dem_contact, overlap);
  FIELD(dem_contact, fn);
  FIELD(dem_contact, fs);
  FIELD(dem_contact, sliding);
  FIELD(dem_contact, dissipation);
  SIZE(dem_contact_cursor);
  FIELD(dem_contact_cursor, stamp);
  FIELD(dem_contact_cursor, stage);
  FIELD(dem_contact_cursor, index);
  SIZE(dem_stress);
  FIELD(dem_stress, s11);
  FIELD(dem_stress, s12);
  FIELD(dem_stress, s21);
  FIELD(dem_stress, s22);
  FIELD(dem_stress, p1);
  FIELD(dem_stress, p2);
  FIELD(dem_stress, dir_x);
  FIELD(dem_stress, dir_y);
  SIZE(dem_ledger);
  FIELD(dem_ledger, start_step);
  FIELD(dem_ledger, w_walls);
  FIELD(dem_ledger, e_kinetic);
  FIELD(dem_ledger, e_elastic);
  FIELD(dem_ledger, e_initial);
  FIELD(dem_ledger, d_friction_dd);
  FIELD(dem_ledger, d_friction_dw);
  FIELD(dem_ledger, d_viscous);
  FIELD(dem_ledger, e_residual);
  FIELD(dem_ledger, step_w_walls);
  FIELD(dem_ledger, step_d_friction_dd);
  FIELD(dem_ledger, step_d_friction_dw);
  FIELD(dem_ledger, step_d_viscous);
  SIZE(dem_params);
  SIZE(dem_protocol_def);
  return 0;
}
