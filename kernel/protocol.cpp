// protocol.cpp - the consolidation -> rest -> shear protocol and, in the shear phase, the
// top wall as a body and the glued discs (see protocol.h).
//
// The top wall as a body follows the discs' central difference: its velocity at half
// steps (u += a dt at the start of a step, drive_kick), its line or belt moved with the
// new velocity, its acceleration from the forces of the step (drive_forces):
//   spring drive   m a = k (x_point - x_belt) + c (-U - u) + F_x      (belt, along x)
//   stress         m a = F_y - p_normal W - c_normal u_y             (line, along y)
// F the force the discs exert on the wall (the glued discs' forces included), W the
// wall's width, m = wall_mass plus the discs glued to it. The disc ledger's w_walls
// books the wall's work on the discs over its actual velocities, so it stays exact.
#include "protocol.h"

#include "measure.h"

namespace dem {

namespace {

// The discs touching a belt at the start of shear (the wall contacts of the last force
// pass) are glued to it: from now on they move with it. The ledger restarts: the glued
// discs are part of the belt, out of the kinetic energy.
template <class R>
void glue_discs(World<R>& w) {
  Drive<R>& d = w.drive;
  for (uint32_t i = 0; i < w.n; ++i) {
    const uint8_t m = w.wall_mask[i];
    uint8_t g = 0;
    if (m & (1u << DEM_WALL_BOTTOM)) g = 1;
    else if (m & (1u << DEM_WALL_TOP)) g = 2;
    // In a box with side walls, none within a diameter of one (wall_pass.h releases
    // them there).
    if (!w.p.periodic_x) {
      const Body<R>& b = w.body[i];
      const R room = Num<R>::from_int(2) * w.r_bound;
      if ((b.x - b.r) - w.walls[DEM_WALL_LEFT].pos < room || w.walls[DEM_WALL_RIGHT].pos - (b.x + b.r) < room) g = 0;
    }
    w.glued[i] = g;
    if (!g) continue;
    ++d.n_glued[g - 1];
    if (g == 2) d.mass = d.mass + w.mass[i];
    const Wall<R>& wall = w.walls[g == 1 ? DEM_WALL_BOTTOM : DEM_WALL_TOP];
    Body<R>& b = w.body[i];
    b.vx = wall.ux;
    b.vy = wall.uy;
    b.omega = R(0);
    w.acc[i].x = w.acc[i].y = w.acc[i].z = R(0);
  }
  if (any_glued(w)) w.ledger.started = 0;
}

// rest_max_time = 0 means no rest phase: the shear starts as soon as the consolidation
// ends, or at once when there is nothing to consolidate (a state carried in from another
// program, tools/lammps_export: the belts then act from the first step's forces). Except
// for glued belts at the start: which discs touch a belt is known only after a force
// pass, so they rest one step (protocol_update then starts the shear, no warning).
template <class R>
int after_compaction(const World<R>& w, bool at_start) {
  if (!(w.proto.rest_max_time == R(0))) return DEM_PHASE_REST;
  return at_start && w.proto.wall_rough == DEM_WALL_GLUED ? DEM_PHASE_REST : DEM_PHASE_SHEAR;
}

template <class R>
void release_all(World<R>& w) {
  if (!any_glued(w)) return;
  for (uint32_t i = 0; i < w.n; ++i) w.glued[i] = 0;
  w.drive.n_glued[0] = w.drive.n_glued[1] = 0;
  w.ledger.started = 0;  // the released discs' kinetic energy enters the ledger
}

}  // namespace

template <class R>
dem_status protocol_start(World<R>& w, const Protocol<R>& def) {
  const R half = Num<R>::from_ratio(1, 2);
  Wall<R>* wl = w.walls;
  R targets[kWalls] = {R(0), R(0), R(0), R(0)};  // left/right unused when periodic
  // Consolidation moves walls inward: a target larger than the box is refused.
  if (def.target_height > wl[DEM_WALL_TOP].pos - wl[DEM_WALL_BOTTOM].pos) return DEM_ERR_RANGE;
  if (w.p.periodic_x) {
    if (!(def.target_width == w.p.period)) return DEM_ERR_RANGE;
  } else {
    if (def.target_width > wl[DEM_WALL_RIGHT].pos - wl[DEM_WALL_LEFT].pos) return DEM_ERR_RANGE;
    const R cx = (wl[DEM_WALL_LEFT].pos + wl[DEM_WALL_RIGHT].pos) * half;
    targets[DEM_WALL_LEFT] = cx - def.target_width * half;
    targets[DEM_WALL_RIGHT] = cx + def.target_width * half;
  }
  const R cy = (wl[DEM_WALL_BOTTOM].pos + wl[DEM_WALL_TOP].pos) * half;
  targets[DEM_WALL_BOTTOM] = cy - def.target_height * half;
  targets[DEM_WALL_TOP] = cy + def.target_height * half;

  release_all(w);
  w.proto = def;
  protocol_enter(w, DEM_PHASE_COMPACT);  // clears nothing the compaction needs
  bool moving = false;
  for (int k = 0; k < kWalls; ++k) {
    Wall<R>& wall = wl[k];
    wall.ux = R(0);
    wall.uy = R(0);
    wall.has_target = 0;
    if (!wall.present || wall.pos == targets[k]) continue;
    const R u = wall.pos < targets[k] ? def.compact_speed : -def.compact_speed;
    if (k == DEM_WALL_LEFT || k == DEM_WALL_RIGHT) wall.ux = u;
    else wall.uy = u;
    wall.target = targets[k];
    wall.has_target = 1;
    moving = true;
  }
  if (!moving) protocol_enter(w, after_compaction(w, true));
  ++w.epoch;
  return DEM_OK;
}

template <class R>
void protocol_stop(World<R>& w) {
  w.phase = DEM_PHASE_IDLE;
  w.phase_start = w.step;
  for (int k = 0; k < kWalls; ++k) w.walls[k].has_target = 0;
  release_all(w);
  ++w.epoch;
}

template <class R>
void protocol_enter(World<R>& w, int phase) {
  w.phase = phase;
  w.phase_start = w.step;
  Wall<R>* wl = w.walls;
  if (phase == DEM_PHASE_REST || phase == DEM_PHASE_SHEAR) {
    for (int k = 0; k < kWalls; ++k) {
      wl[k].ux = R(0);
      wl[k].uy = R(0);
      wl[k].has_target = 0;
    }
  }
  if (phase == DEM_PHASE_SHEAR) {
    Drive<R>& d = w.drive;
    d = Drive<R>{R(0), R(0), R(0), R(0), R(0), w.proto.wall_mass, {0, 0}, 0};
    wl[DEM_WALL_BOTTOM].ux = w.proto.shear_speed;
    // The spring's belt starts at rest; its far end moves at -U from now on.
    if (w.proto.drive != DEM_DRIVE_SPRING) wl[DEM_WALL_TOP].ux = -w.proto.shear_speed;
    if (w.proto.wall_rough == DEM_WALL_GLUED) glue_discs(w);
  }
}

template <class R>
void protocol_update(World<R>& w) {
  if (w.phase == DEM_PHASE_COMPACT) {
    for (int k = 0; k < kWalls; ++k) {
      const Wall<R>& wall = w.walls[k];
      if (wall.present && wall.has_target && !(wall.pos == wall.target)) return;
    }
    protocol_enter(w, after_compaction(w, false));
  } else if (w.phase == DEM_PHASE_REST) {
    const R rs = w.proto.rest_speed;
    if (w.max_speed2 < rs * rs || w.proto.rest_max_time == R(0)) {
      protocol_enter(w, DEM_PHASE_SHEAR);
    } else if (Num<R>::from_int(static_cast<int64_t>(w.step - w.phase_start)) * w.p.dt >= w.proto.rest_max_time) {
      raise_warning(w, DEM_WARN_REST_TIMEOUT);
      protocol_enter(w, DEM_PHASE_SHEAR);
    }
  }
}

template <class R>
void drive_kick(World<R>& w) {
  if (!drive_active(w)) return;
  Wall<R>& top = w.walls[DEM_WALL_TOP];
  Drive<R>& d = w.drive;
  const R dt = w.p.dt;
  if (w.proto.drive == DEM_DRIVE_SPRING) {
    top.ux = top.ux + d.a_belt * dt;
    d.x_belt = d.x_belt + top.ux * dt;
    d.x_point = d.x_point - w.proto.shear_speed * dt;
  }
  if (w.proto.confine == DEM_CONFINE_STRESS) top.uy = top.uy + d.a_normal * dt;  // move_walls moves the line
}

template <class R>
void drive_forces(World<R>& w) {
  if (!drive_active(w)) return;
  const Wall<R>& top = w.walls[DEM_WALL_TOP];
  Drive<R>& d = w.drive;
  if (w.proto.drive == DEM_DRIVE_SPRING) {
    d.f_spring = w.proto.k_drive * (d.x_point - d.x_belt) + w.proto.c_drive * (-w.proto.shear_speed - top.ux);
    d.a_belt = (d.f_spring + top.fx) / d.mass;
  }
  if (w.proto.confine == DEM_CONFINE_STRESS) {
    const R width = w.p.periodic_x ? w.p.period : w.walls[DEM_WALL_RIGHT].pos - w.walls[DEM_WALL_LEFT].pos;
    d.a_normal = (top.fy - w.proto.p_normal * width - w.proto.c_normal * top.uy) / d.mass;
  }
}

template dem_status protocol_start<double>(World<double>&, const Protocol<double>&);
template void protocol_stop<double>(World<double>&);
template void protocol_enter<double>(World<double>&, int);
template void protocol_update<double>(World<double>&);
template void drive_kick<double>(World<double>&);
template void drive_forces<double>(World<double>&);
template dem_status protocol_start<Fixed>(World<Fixed>&, const Protocol<Fixed>&);
template void protocol_stop<Fixed>(World<Fixed>&);
template void protocol_enter<Fixed>(World<Fixed>&, int);
template void protocol_update<Fixed>(World<Fixed>&);
template void drive_kick<Fixed>(World<Fixed>&);
template void drive_forces<Fixed>(World<Fixed>&);

}  // namespace dem
