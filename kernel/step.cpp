// step.cpp - the integrator (eqs 1-3), the force pass (eqs 4-14) and the protocol's
// phase transitions. The contact law itself is in contact_law.h.
//
// Canonical order of accumulation (so results do not depend on cell size or skin):
// every disc's force starts at zero, receives its disc-disc contacts in (i, j) order
// of the sorted near-pair list, then its wall contacts (left, right, bottom, top),
// then the viscous terms.
#include "step.h"

#include "contact_law.h"
#include "measure.h"
#include "neighbor.h"

namespace dem {

namespace {

// ---- Step 1: move discs and walls ---------------------------------------------------

// Also books the viscous dissipation: the viscous force of the last force pass,
// -cv v_old, works over this kick on (v_old + v_new)/2 (the kinetic-energy identity of
// the scheme: K(new) - K(old) = dt sum F . (v_old + v_new)/2 exactly).
template <class R, bool kEuler, bool kPeriodic, bool kUnforced>
void integrate(World<R>& w) {
  const R dt = w.p.dt;
  R lin = R(0), rot = R(0);  // sum v_old.(v_old + v_new), sum omega_old (omega_old + omega_new)
  const R x0 = w.walls[DEM_WALL_LEFT].pos, x1 = w.walls[DEM_WALL_RIGHT].pos, period = w.p.period;
  Body<R>* body = w.body;
  Vec3<R>* acc = w.acc;
  for (uint32_t i = 0, n = w.n; i < n; ++i) {
    Body<R>& b = body[i];
    const Vec3<R> a = acc[i];
    acc[i] = Vec3<R>{R(0), R(0), R(0), R(0)};  // becomes the force accumulator of step 2
    const R vx0 = b.vx, vy0 = b.vy, w0 = b.w;
    R mx, my;
    if constexpr (kEuler) {  // eq (2) as printed: positions move with the old velocity
      mx = b.vx * dt;
      my = b.vy * dt;
      w.theta[i] += b.w * dt;
      b.vx += a.x * dt;
      b.vy += a.y * dt;
      b.w += a.z * dt;
    } else {                 // central difference: v at half steps, x moves with the new v
      b.vx += a.x * dt;
      b.vy += a.y * dt;
      b.w += a.z * dt;
      mx = b.vx * dt;
      my = b.vy * dt;
      w.theta[i] += b.w * dt;
    }
    if (!kUnforced || !w.unforced[i]) {  // a disc added since the last force pass had no
      lin = lin + (vx0 * (vx0 + b.vx) + vy0 * (vy0 + b.vy));  // viscous force in its a
      rot = rot + w0 * (w0 + b.w);
    }
    if constexpr (kUnforced) w.unforced[i] = 0;
    b.x += mx;
    b.y += my;
    w.disp_x[i] += mx;
    w.disp_y[i] += my;
    if constexpr (kPeriodic) {
      if (b.x >= x1) {
        b.x -= period;
      } else if (b.x < x0) {
        b.x += period;
        if (b.x >= x1) b.x = x0;  // -tiny + period rounds to period: same point, kept in range
      }
    }
  }
  const R half_dt = dt * Num<R>::from_ratio(1, 2);
  w.ledger.step_d_visc = (w.p.cv * lin + w.p.cv_rot * rot) * half_dt;
  w.ledger.d_visc = w.ledger.d_visc + w.ledger.step_d_visc;
}

// Eq (3): the normal velocity moves a wall line; a compaction target stops it exactly.
template <class R>
void move_walls(World<R>& w) {
  for (int k = 0; k < kWalls; ++k) {
    Wall<R>& wall = w.walls[k];
    if (!wall.present) continue;
    const R u = (k == DEM_WALL_LEFT || k == DEM_WALL_RIGHT) ? wall.ux : wall.uy;
    R pos = wall.pos + u * w.p.dt;
    if (wall.has_target) {
      if ((u > R(0) && pos > wall.target) || (u < R(0) && pos < wall.target)) pos = wall.target;
    }
    wall.moved = pos - wall.pos;  // the ledger books the normal work over the actual move
    wall.pos = pos;
  }
}

// ---- Step 2: forces -------------------------------------------------------------------

template <class R>
void raise_warning(World<R>& w, uint32_t bit) {
  if (w.warnings & bit) return;
  if (!w.warnings) w.first_warning_step = w.step;
  w.warning_step[bit == DEM_WARN_DEEP_OVERLAP ? 0 : 1] = w.step;
  w.warnings |= bit;
}

template <class R>
struct PassCounts {
  uint32_t contacts = 0, wall_contacts = 0, sliding = 0;
  bool deep = false;
  R plastic_dd = R(0), plastic_dw = R(0);  // friction dissipation of this step
};

template <class R, bool kPeriodic, int kLaw, int kLever>
void pair_pass(World<R>& w, PassCounts<R>* pc) {
  const R dt = w.p.dt, cn = w.p.cn, cs = w.p.cs, ck = w.p.ck, inv_cs = w.p.inv_cs;
  const R period = w.p.period, half = period * Num<R>::from_ratio(1, 2);
  const PairIJ* pairs = w.pairs[w.cur];
  R* pfs = w.pair_fs[w.cur];
  R* pdiss = w.pair_diss[w.cur];
  uint8_t* flags = w.pair_flags[w.cur];
  R plastic = R(0);
  const Body<R>* body = w.body;
  Vec3<R>* f = w.acc;
  uint32_t contacts = 0, sliding = 0;
  bool deep = false;
  for (uint32_t k = 0, np = w.np; k < np; ++k) {
    const uint32_t i = pairs[k].i, j = pairs[k].j;
    const Body<R>& a = body[i];
    const Body<R>& b = body[j];
    R dx = b.x - a.x;
    if constexpr (kPeriodic) dx = wrap_dx(dx, period, half);
    const R dy = b.y - a.y;
    const R rs = a.r + b.r;
    const R d2 = dx * dx + dy * dy;
    if (!(d2 < rs * rs)) {  // apart: the history is dropped (MODEL.md, eq 9 paragraph)
      pfs[k] = R(0);
      pdiss[k] = R(0);
      flags[k] = 0;
      continue;
    }
    R d, nx, ny;
    if (d2 > R(0)) {
      d = Num<R>::sqrt(d2);
      const R inv = Num<R>::from_int(1) / d;
      nx = dx * inv;
      ny = dy * inv;
    } else {  // coincident centres: any normal will do, pick +x
      d = R(0);
      nx = Num<R>::from_int(1);
      ny = R(0);
    }
    const R h = rs - d;
    deep |= h > num_min(a.r, b.r);
    const R fn = normal_force<R, kLaw>(cn, h);
    const R ai = lever_arm<R, kLever>(a.r, h), aj = lever_arm<R, kLever>(b.r, h);
    // Slip rate of i relative to j at the contact, along t = (-ny, nx), eq (7).
    const R dvx = a.vx - b.vx, dvy = a.vy - b.vy;
    const R vt = (dvy * nx - dvx * ny) + a.w * ai + b.w * aj;
    bool slide;
    R work = R(0);
    const R fs = tangential_force(pfs[k], vt, dt, cs, inv_cs, ck * fn, &slide, &work);
    pfs[k] = fs;
    flags[k] = static_cast<uint8_t>(kTouching | (slide ? kSliding : 0));
    ++contacts;
    if (slide) {
      ++sliding;
      pdiss[k] = pdiss[k] + work;
      plastic = plastic + work;
    }
    // Force on j: fn n - fs t; on i the opposite, -fn n + fs t.
    const R gx = fn * nx + fs * ny;
    const R gy = fn * ny - fs * nx;
    f[i].x -= gx;
    f[i].y -= gy;
    f[i].z += ai * fs;
    f[j].x += gx;
    f[j].y += gy;
    f[j].z += aj * fs;
  }
  pc->contacts = contacts;
  pc->sliding += sliding;
  pc->deep |= deep;
  pc->plastic_dd = plastic;
}

// One disc-wall contact. The wall's inward normal is -n; n points from the disc to the
// wall; t = (-ny, nx). (ux, uy) is the wall surface velocity (its belt speed enters the
// slip; its normal speed is along n and drops out of the tangential projection).
template <class R, int kLaw, int kLever, int kWall>
inline void wall_contact(World<R>& w, uint32_t i, R h, uint8_t* mask, PassCounts<R>* pc) {
  constexpr int nxi = kWall == DEM_WALL_LEFT ? -1 : kWall == DEM_WALL_RIGHT ? 1 : 0;
  constexpr int nyi = kWall == DEM_WALL_BOTTOM ? -1 : kWall == DEM_WALL_TOP ? 1 : 0;
  const Body<R>& b = w.body[i];
  Wall<R>& wall = w.walls[kWall];
  pc->deep |= h > b.r;
  const R fn = normal_force<R, kLaw>(w.p.cn, h);
  const R a = lever_arm<R, kLever>(b.r, h);
  // (v - u).t with t = (-nyi, nxi), written out per wall so no term is multiplied by 0.
  R vt_lin;
  if constexpr (kWall == DEM_WALL_LEFT) vt_lin = wall.uy - b.vy;         // t = (0, -1)
  else if constexpr (kWall == DEM_WALL_RIGHT) vt_lin = b.vy - wall.uy;   // t = (0, 1)
  else if constexpr (kWall == DEM_WALL_BOTTOM) vt_lin = b.vx - wall.ux;  // t = (1, 0)
  else vt_lin = wall.ux - b.vx;                                          // t = (-1, 0)
  const R vt = vt_lin + b.w * a;
  bool slide;
  R work = R(0);
  const R fs = tangential_force(w.wall_fs[i][kWall], vt, w.p.dt, w.p.cs, w.p.inv_cs, w.p.ck * fn, &slide, &work);
  w.wall_fs[i][kWall] = fs;
  *mask |= static_cast<uint8_t>((1u << kWall) | (slide ? 16u << kWall : 0u));
  ++pc->wall_contacts;
  if (slide) {
    ++pc->sliding;
    w.wall_diss[i][kWall] = w.wall_diss[i][kWall] + work;
    pc->plastic_dw = pc->plastic_dw + work;
  }
  // Force on the disc: -fn n + fs t.
  R fx, fy;
  if constexpr (nxi != 0) {
    fx = nxi < 0 ? fn : -fn;
    fy = nxi < 0 ? -fs : fs;
  } else {
    fx = nyi < 0 ? fs : -fs;
    fy = nyi < 0 ? fn : -fn;
  }
  Vec3<R>& f = w.acc[i];
  f.x += fx;
  f.y += fy;
  f.z += a * fs;
  wall.fx -= fx;
  wall.fy -= fy;
}

// Only the discs the last rebuild found near a wall (neighbor.cpp) are visited, in
// increasing id: every other disc has no wall contact and no wall history.
template <class R, bool kPeriodic, int kLaw, int kLever>
void wall_pass(World<R>& w, PassCounts<R>* pc) {
  const R wl = w.walls[DEM_WALL_LEFT].pos, wr = w.walls[DEM_WALL_RIGHT].pos;
  const R wb = w.walls[DEM_WALL_BOTTOM].pos, wt = w.walls[DEM_WALL_TOP].pos;
  for (uint32_t q = 0, nq = w.n_near_wall; q < nq; ++q) {
    const uint32_t i = w.near_wall[q];
    const Body<R>& b = w.body[i];
    uint8_t mask = 0;
    if constexpr (!kPeriodic) {
      const R hl = b.r - (b.x - wl);
      if (hl > R(0)) wall_contact<R, kLaw, kLever, DEM_WALL_LEFT>(w, i, hl, &mask, pc);
      const R hr = b.r - (wr - b.x);
      if (hr > R(0)) wall_contact<R, kLaw, kLever, DEM_WALL_RIGHT>(w, i, hr, &mask, pc);
    }
    const R hb = b.r - (b.y - wb);
    if (hb > R(0)) wall_contact<R, kLaw, kLever, DEM_WALL_BOTTOM>(w, i, hb, &mask, pc);
    const R ht = b.r - (wt - b.y);
    if (ht > R(0)) wall_contact<R, kLaw, kLever, DEM_WALL_TOP>(w, i, ht, &mask, pc);
    // Contacts that opened lose their history (only discs that had one are written).
    const uint8_t opened = static_cast<uint8_t>(w.wall_mask[i] & ~mask & 15u);
    if (opened) {
      for (int k = 0; k < kWalls; ++k)
        if (opened & (1u << k)) {
          w.wall_fs[i][k] = R(0);
          w.wall_diss[i][k] = R(0);
        }
    }
    w.wall_mask[i] = mask;
  }
}

// Viscous terms (eq 10), accelerations (eqs 13-14), and what the next step needs to
// know: the largest predicted displacement since the last rebuild, and the largest
// speed (rest criterion). Returns false when the state is no longer finite.
template <class R, bool kEuler, bool kRest>
bool finish_pass(World<R>& w) {
  const R dt = w.p.dt, cv = w.p.cv, cvr = w.p.cv_rot, huge = Num<R>::huge();
  R pred = R(0), speed2 = R(0);
  bool ok = true;
  for (uint32_t i = 0, n = w.n; i < n; ++i) {
    const Body<R>& b = w.body[i];
    Vec3<R>& a = w.acc[i];
    const R fx = a.x - cv * b.vx;
    const R fy = a.y - cv * b.vy;
    const R tq = a.z - cvr * b.w;
    a.x = fx * w.inv_mass[i];
    a.y = fy * w.inv_mass[i];
    a.z = tq * w.inv_inertia[i];
    R mx, my;
    if constexpr (kEuler) {
      mx = b.vx * dt;
      my = b.vy * dt;
    } else {
      mx = (b.vx + a.x * dt) * dt;
      my = (b.vy + a.y * dt) * dt;
    }
    const R px = w.disp_x[i] + mx, py = w.disp_y[i] + my;
    const R p2 = px * px + py * py;
    // NaN and infinities fail the bounds (p2 carries v and a; a.z reaches w next step).
    ok &= (p2 < huge) & (Num<R>::abs(b.w) < huge);
    pred = num_max(pred, p2);
    if constexpr (kRest) speed2 = num_max(speed2, disc_speed2(b));
  }
  w.pred_disp2 = pred;
  if constexpr (kRest) w.max_speed2 = speed2;
  return ok;
}

// The accumulators w.acc were zeroed by integrate().
template <class R, bool kPeriodic, int kLaw, int kLever>
bool force_pass_t(World<R>& w) {
  for (int k = 0; k < kWalls; ++k) {
    w.walls[k].fx = R(0);
    w.walls[k].fy = R(0);
  }
  PassCounts<R> pc;
  pair_pass<R, kPeriodic, kLaw, kLever>(w, &pc);
  wall_pass<R, kPeriodic, kLaw, kLever>(w, &pc);
  w.n_contacts = pc.contacts;
  w.n_wall_contacts = pc.wall_contacts;
  w.n_sliding = pc.sliding;
  if (pc.deep) raise_warning(w, DEM_WARN_DEEP_OVERLAP);
  // Ledger: friction of this step, and the work of the wall forces F_w (on the discs,
  // the opposite of the stored reaction): the normal part over the wall's actual move
  // this step (a compaction stops exactly on its target), the tangential part over the
  // belt's travel u_t dt.
  Ledger<R>& L = w.ledger;
  R ww = R(0);
  for (int k = 0; k < kWalls; ++k) {
    const Wall<R>& wall = w.walls[k];
    if (!wall.present) continue;
    const bool vertical = k == DEM_WALL_LEFT || k == DEM_WALL_RIGHT;
    const R fn = vertical ? wall.fx : wall.fy, ft = vertical ? wall.fy : wall.fx;
    const R ut = vertical ? wall.uy : wall.ux;
    ww = ww - (fn * wall.moved + ft * (ut * w.p.dt));
  }
  L.step_w_walls = ww;
  L.step_d_dd = pc.plastic_dd;
  L.step_d_dw = pc.plastic_dw;
  L.w_walls = L.w_walls + L.step_w_walls;
  L.d_dd = L.d_dd + L.step_d_dd;
  L.d_dw = L.d_dw + L.step_d_dw;
  const bool euler = w.p.integrator == DEM_INTEGRATOR_EULER;
  bool ok;
  if (w.phase == DEM_PHASE_REST) ok = euler ? finish_pass<R, true, true>(w) : finish_pass<R, false, true>(w);
  else ok = euler ? finish_pass<R, true, false>(w) : finish_pass<R, false, false>(w);
  // The wall forces reach no disc check (a fixed-point overflow in their sums would
  // otherwise show only as NaN in the ledger and the readers).
  return ok && is_finite(ww);
}

template <class R>
bool force_pass(World<R>& w) {
  const bool per = w.p.periodic_x != 0;
  const bool hertz = w.p.normal_law == DEM_NORMAL_HERTZ;
  const bool contact = w.p.lever == DEM_LEVER_CONTACT;
  if (per) {
    if (hertz) return contact ? force_pass_t<R, true, 1, 1>(w) : force_pass_t<R, true, 1, 0>(w);
    return contact ? force_pass_t<R, true, 0, 1>(w) : force_pass_t<R, true, 0, 0>(w);
  }
  if (hertz) return contact ? force_pass_t<R, false, 1, 1>(w) : force_pass_t<R, false, 1, 0>(w);
  return contact ? force_pass_t<R, false, 0, 1>(w) : force_pass_t<R, false, 0, 0>(w);
}

// Phase transitions, checked after the forces of a step.
template <class R>
void protocol_update(World<R>& w) {
  if (w.phase == DEM_PHASE_COMPACT) {
    for (int k = 0; k < kWalls; ++k) {
      const Wall<R>& wall = w.walls[k];
      if (wall.present && wall.has_target && !(wall.pos == wall.target)) return;
    }
    protocol_enter(w, DEM_PHASE_REST);
  } else if (w.phase == DEM_PHASE_REST) {
    const R rs = w.proto.rest_speed;
    if (w.max_speed2 < rs * rs) {
      protocol_enter(w, DEM_PHASE_SHEAR);
    } else if (Num<R>::from_int(static_cast<int64_t>(w.step - w.phase_start)) * w.p.dt >= w.proto.rest_max_time) {
      raise_warning(w, DEM_WARN_REST_TIMEOUT);
      protocol_enter(w, DEM_PHASE_SHEAR);
    }
  }
}

}  // namespace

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
    wl[DEM_WALL_BOTTOM].ux = w.proto.shear_speed;
    wl[DEM_WALL_TOP].ux = -w.proto.shear_speed;
  }
}

// Whether a wall moved a quarter of the skin since the last rebuild (the near-wall list
// assumes it did not).
template <class R>
bool walls_moved(const World<R>& w) {
  const R lim = w.skin_used * Num<R>::from_ratio(1, 4);
  for (int k = 0; k < kWalls; ++k) {
    const R d = w.walls[k].pos - w.wall_at_build[k];
    // The coming move too: the test is made before it.
    const R u = (k == DEM_WALL_LEFT || k == DEM_WALL_RIGHT) ? w.walls[k].ux : w.walls[k].uy;
    if (!(Num<R>::abs(d) + Num<R>::abs(u * w.p.dt) < lim)) return true;
  }
  return false;
}

template <class R>
dem_status world_step(World<R>& w) {
  if (w.halted != DEM_OK) return w.halted;
  if (!w.list_valid || !(w.pred_disp2 < w.rebuild_limit2) || walls_moved(w)) {
    const dem_status s = rebuild_pairs(w);
    if (s != DEM_OK) return s;
    ++w.n_rebuilds;  // counted here: a reader's rebuild of a stale list is not a step's
  }
  if (!w.ledger.started) ledger_start(w);  // after the rebuild: every contact is listed
  const bool euler = w.p.integrator == DEM_INTEGRATOR_EULER;
  if (w.any_unforced) {  // first step after discs were added or changed
    if (w.p.periodic_x) euler ? integrate<R, true, true, true>(w) : integrate<R, false, true, true>(w);
    else euler ? integrate<R, true, false, true>(w) : integrate<R, false, false, true>(w);
    w.any_unforced = 0;
  } else if (w.p.periodic_x) {
    euler ? integrate<R, true, true, false>(w) : integrate<R, false, true, false>(w);
  } else {
    euler ? integrate<R, true, false, false>(w) : integrate<R, false, false, false>(w);
  }
  move_walls(w);
  ++w.step;
  ++w.epoch;
  if (!force_pass(w)) {
    w.halted = DEM_ERR_UNSTABLE;
    return w.halted;
  }
  protocol_update(w);
  return DEM_OK;
}

template dem_status world_step<double>(World<double>&);
template void protocol_enter<double>(World<double>&, int);
template dem_status world_step<Fixed>(World<Fixed>&);
template void protocol_enter<Fixed>(World<Fixed>&, int);

}  // namespace dem
