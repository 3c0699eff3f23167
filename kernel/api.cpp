// api.cpp - the C ABI (dem.h): argument checks, then dispatch to World<R>.
//
// Rule: every function validates everything before it changes anything, so a call
// that returns an error has left the world exactly as it was.
#include "contact_law.h"
#include "dem.h"
#include "measure.h"
#include "neighbor.h"
#include "prepare.h"
#include "snapshot.h"
#include "step.h"
#include "world.h"

using namespace dem;

namespace {

using WorldD = World<double>;

inline bool fin(double v) { return is_finite(v); }

// The integer in an enum field written by a C caller: reading it as the C++ enum type
// would be undefined for values outside the enumerators, so copy its bytes.
template <class E>
inline int enum_int(const E& e) {
  static_assert(sizeof(E) == sizeof(int), "C enums are int-sized");
  int v;
  __builtin_memcpy(&v, &e, sizeof v);
  return v;
}

// The world behind a handle, or null when the memory does not hold one.
inline WorldD* as_world(dem_world* w) {
  if (!w) return nullptr;
  WorldD* x = reinterpret_cast<WorldD*>(w);
  return (x->magic == kWorldMagic && x->number == DEM_NUMBER_DOUBLE) ? x : nullptr;
}
inline const WorldD* as_world(const dem_world* w) { return as_world(const_cast<dem_world*>(w)); }

inline dem_status world_error(const dem_world* w) { return w ? DEM_ERR_NOT_WORLD : DEM_ERR_NULL; }

dem_status check_params(const dem_params* p) {
  if (!p) return DEM_ERR_NULL;
  const double v[] = {p->dt, p->cn, p->cs, p->ck, p->cv, p->cv_rot, p->box_left, p->box_right,
                      p->box_bottom, p->box_top, p->skin, p->cell_size};
  for (double x : v)
    if (!fin(x)) return DEM_ERR_NOT_FINITE;
  if (!(p->dt > 0.0) || !(p->cn > 0.0) || p->cs < 0.0 || p->ck < 0.0 || p->cv < 0.0 || p->cv_rot < 0.0)
    return DEM_ERR_RANGE;
  if (!(p->box_right > p->box_left) || !(p->box_top > p->box_bottom)) return DEM_ERR_RANGE;
  if (p->skin < 0.0 || p->cell_size < 0.0) return DEM_ERR_RANGE;
  const int integ = enum_int(p->integrator), law = enum_int(p->normal_law), lever = enum_int(p->lever);
  if (integ != DEM_INTEGRATOR_CENTRAL && integ != DEM_INTEGRATOR_EULER) return DEM_ERR_RANGE;
  if (law != DEM_NORMAL_LINEAR && law != DEM_NORMAL_HERTZ) return DEM_ERR_RANGE;
  if (lever != DEM_LEVER_RADIUS && lever != DEM_LEVER_CONTACT) return DEM_ERR_RANGE;
  if (p->periodic_x != 0 && p->periodic_x != 1) return DEM_ERR_RANGE;
  if (enum_int(p->number) != DEM_NUMBER_DOUBLE) return DEM_ERR_RANGE;
  return DEM_OK;
}

// Constants of a disc definition; writes the resolved inertia.
dem_status check_disc_constants(double r, double m, double inertia, double* out_inertia) {
  if (!fin(r) || !fin(m) || !fin(inertia)) return DEM_ERR_NOT_FINITE;
  if (!(r > 0.0) || !(m > 0.0) || inertia < 0.0) return DEM_ERR_RANGE;
  const double I = inertia == 0.0 ? 0.5 * m * r * r : inertia;
  if (!(I > 0.0) || !fin(I)) return DEM_ERR_RANGE;  // underflow/overflow of m r^2 / 2
  *out_inertia = I;
  return DEM_OK;
}

// A disc definition against world w.
dem_status check_disc_def(const WorldD& w, const dem_disc_def* d, double* out_inertia) {
  const double v[] = {d->x, d->y, d->theta, d->vx, d->vy, d->omega};
  for (double x : v)
    if (!fin(x)) return DEM_ERR_NOT_FINITE;
  const dem_status s = check_disc_constants(d->r, d->m, d->inertia, out_inertia);
  if (s != DEM_OK) return s;
  const double huge = Num<double>::huge();
  for (double x : v)
    if (!(x < huge && x > -huge)) return DEM_ERR_RANGE;
  const Wall<double>* wl = w.walls;
  if (w.p.periodic_x) {
    if (!(d->x >= wl[DEM_WALL_LEFT].pos && d->x < wl[DEM_WALL_RIGHT].pos)) return DEM_ERR_GEOMETRY;
    // Minimum image must be unique for the largest pair cut-off (r_bound bounds the
    // other radii in O(1); it may exceed them after a disc shrank, which only errs on
    // the side of refusing).
    const double rmax = num_max(d->r, w.r_bound);
    if (!(2.0 * (2.0 * rmax + w.p.skin) < w.p.period)) return DEM_ERR_GEOMETRY;
  } else if (!(d->x >= wl[DEM_WALL_LEFT].pos && d->x <= wl[DEM_WALL_RIGHT].pos)) {
    return DEM_ERR_GEOMETRY;
  }
  if (!(d->y >= wl[DEM_WALL_BOTTOM].pos && d->y <= wl[DEM_WALL_TOP].pos)) return DEM_ERR_GEOMETRY;
  return DEM_OK;
}

// The near-pair list is a cache of the positions, not state: a reader rebuilds it when a
// change (or the absence of any step yet) left it stale, so it sees every contact.
// Results never depend on when the list was built.
dem_status ensure_list(const WorldD* w) {
  if (w->list_valid) return DEM_OK;
  return rebuild_pairs(*const_cast<WorldD*>(w));
}

void write_disc(WorldD& w, uint32_t id, const dem_disc_def* d, double inertia) {
  const uint8_t keep_mask = w.wall_mask[id];
  const double keep_fs[kWalls] = {w.wall_fs[id][0], w.wall_fs[id][1], w.wall_fs[id][2], w.wall_fs[id][3]};
  const bool existing = id < w.n;
  disc_init(w, id, d->x, d->y, d->r, d->m, inertia);
  if (existing) {  // dem_set_disc keeps the wall histories (see dem.h)
    for (int k = 0; k < kWalls; ++k) w.wall_fs[id][k] = keep_fs[k];
    w.wall_mask[id] = keep_mask;
  }
  w.r_bound = num_max(w.r_bound, d->r);
  w.theta[id] = d->theta;
  w.body[id].vx = d->vx;
  w.body[id].vy = d->vy;
  w.body[id].w = d->omega;
  w.list_valid = 0;
  w.ledger.started = 0;
  ++w.epoch;
}

// The world's computing parameters from its definition (init and snapshot load).
void params_from_def(WorldD& w, const dem_params& d) {
  w.def = d;
  Params<double>& p = w.p;
  p.dt = d.dt;
  p.cn = d.cn;
  p.cs = d.cs;
  p.ck = d.ck;
  p.cv = d.cv;
  p.cv_rot = d.cv_rot;
  p.inv_cs = d.cs > 0.0 ? 1.0 / d.cs : 0.0;
  p.skin = d.skin;
  p.cell_size = d.cell_size;
  p.period = d.box_right - d.box_left;
  p.integrator = enum_int(d.integrator);
  p.normal_law = enum_int(d.normal_law);
  p.lever = enum_int(d.lever);
  p.periodic_x = d.periodic_x;
  p.number = enum_int(d.number);
  p.seed = d.seed;
}

// Caches and bookkeeping that are not state, as after init (list rebuilt next step).
void reset_caches(WorldD& w) {
  w.epoch = 1;
  w.list_valid = 0;
  w.skin_used = w.p.skin;
  w.rebuild_limit2 = 0.0;
  w.pred_disp2 = 0.0;
  w.n_rebuilds = 0;
  w.max_speed2 = 0.0;
  for (uint32_t i = 0; i < w.n; ++i) w.disp_x[i] = w.disp_y[i] = 0.0;
}

// MXCSR's flush-to-zero (bit 15), denormals-are-zero (bit 6) and rounding control
// (bits 13-14, 0 = to nearest): any of them makes results differ from a standard IEEE
// machine. (Other targets: no known flag to read.)
bool fp_env_standard() {
#if defined(__x86_64__) || (defined(__i386__) && defined(__SSE2__))
  uint32_t csr = 0;
  __asm__ volatile("stmxcsr %0" : "=m"(csr));
  return (csr & ((1u << 15) | (1u << 6) | (3u << 13))) == 0;
#else
  return true;
#endif
}

}  // namespace

extern "C" {

const char* dem_status_str(dem_status s) {
  switch (s) {
    case DEM_OK: return "ok";
    case DEM_END: return "no more items";
    case DEM_ERR_NULL: return "a required pointer is null";
    case DEM_ERR_NOT_FINITE: return "a number is NaN or infinite";
    case DEM_ERR_RANGE: return "a value is outside its allowed range";
    case DEM_ERR_CAPACITY: return "a compile-time capacity (DEM_MAX_DISCS, DEM_MAX_PAIRS) would be exceeded";
    case DEM_ERR_BUFFER: return "the memory given is too small or misaligned";
    case DEM_ERR_NOT_WORLD: return "the pointer does not hold an initialised world";
    case DEM_ERR_INDEX: return "disc or wall index out of range";
    case DEM_ERR_STATE: return "the call is not valid in the world's current state";
    case DEM_ERR_GEOMETRY: return "a disc lies outside the box, or the periodic box is too narrow";
    case DEM_ERR_UNSTABLE: return "the state became non-finite (unstable run): the world is halted";
    case DEM_ERR_CORRUPT: return "the snapshot is truncated, padded or fails its checksum";
    case DEM_ERR_VERSION: return "the snapshot has another format version or number type";
    case DEM_STATUS_COUNT: break;
  }
  return "unknown status";
}

const char* dem_phase_str(dem_phase ph) {
  switch (ph) {
    case DEM_PHASE_IDLE: return "idle";
    case DEM_PHASE_COMPACT: return "compact";
    case DEM_PHASE_REST: return "rest";
    case DEM_PHASE_SHEAR: return "shear";
  }
  return "unknown";
}

dem_params dem_default_params(void) {
  dem_params p;
  p.dt = 1e-3;
  p.cn = 1e4;
  p.cs = 1e4;
  p.ck = 0.5;
  p.cv = 10.0;
  p.cv_rot = 10.0;
  p.integrator = DEM_INTEGRATOR_CENTRAL;
  p.normal_law = DEM_NORMAL_LINEAR;
  p.lever = DEM_LEVER_RADIUS;
  p.periodic_x = 0;
  p.box_left = 0.0;
  p.box_right = 20.0;
  p.box_bottom = 0.0;
  p.box_top = 20.0;
  p.skin = 0.2;
  p.cell_size = 0.0;
  p.seed = 1;
  p.number = DEM_NUMBER_DOUBLE;
  return p;
}

size_t dem_world_size(void) { return sizeof(WorldD); }
size_t dem_world_align(void) { return alignof(WorldD); }

dem_status dem_world_init(void* mem, size_t bytes, const dem_params* params, dem_world** out) {
  if (!mem || !out) return DEM_ERR_NULL;
  const dem_status s = check_params(params);
  if (s != DEM_OK) return s;
  if (bytes < sizeof(WorldD) || reinterpret_cast<uintptr_t>(mem) % alignof(WorldD) != 0) return DEM_ERR_BUFFER;
  if (params->periodic_x && !(2.0 * (2.0 * 0.0 + params->skin) < params->box_right - params->box_left))
    return DEM_ERR_GEOMETRY;

  WorldD& w = *static_cast<WorldD*>(mem);
  w.magic = 0;  // not a world until fully written
  w.number = enum_int(params->number);
  params_from_def(w, *params);
  w.n = 0;
  w.any_unforced = 0;
  w.r_bound = 0.0;
  w.step = 0;
  rng_seed(&w.rng, params->seed);
  const double pos[kWalls] = {params->box_left, params->box_right, params->box_bottom, params->box_top};
  for (int k = 0; k < kWalls; ++k) {
    Wall<double>& wall = w.walls[k];
    wall.pos = pos[k];
    wall.ux = wall.uy = wall.target = wall.fx = wall.fy = wall.moved = 0.0;
    wall.has_target = 0;
    wall.present = !(params->periodic_x && (k == DEM_WALL_LEFT || k == DEM_WALL_RIGHT));
  }
  w.proto = Protocol<double>{0, 0, 0, 0, 0, 0};
  w.phase = DEM_PHASE_IDLE;
  w.phase_start = 0;
  w.np = 0;
  w.n_near_wall = 0;
  w.cur = 0;
  reset_caches(w);
  w.n_contacts = w.n_wall_contacts = w.n_sliding = 0;
  w.warnings = 0;
  w.first_warning_step = 0;
  w.warning_step[0] = w.warning_step[1] = 0;
  w.halted = DEM_OK;
  w.ledger = Ledger<double>{0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  if (!fp_env_standard()) w.warnings = DEM_WARN_FP_ENV;  // raised at step 0
  w.magic = kWorldMagic;
  *out = reinterpret_cast<dem_world*>(&w);
  return DEM_OK;
}

dem_status dem_world_get_params(const dem_world* h, dem_params* out) {
  const WorldD* w = as_world(h);
  if (!w) return world_error(h);
  if (!out) return DEM_ERR_NULL;
  *out = w->def;
  return DEM_OK;
}

dem_disc_def dem_default_disc_def(void) {
  dem_disc_def d;
  d.x = d.y = 0.0;
  d.r = 1.0;
  d.m = 1.0;
  d.inertia = 0.0;
  d.theta = d.vx = d.vy = d.omega = 0.0;
  return d;
}

dem_status dem_add_disc(dem_world* h, const dem_disc_def* def, uint32_t* out_id) {
  WorldD* w = as_world(h);
  if (!w) return world_error(h);
  if (!def) return DEM_ERR_NULL;
  if (w->halted != DEM_OK) return DEM_ERR_STATE;
  double inertia;
  const dem_status s = check_disc_def(*w, def, &inertia);
  if (s != DEM_OK) return s;
  if (w->n >= kMaxDiscs) return DEM_ERR_CAPACITY;
  const uint32_t id = w->n;
  write_disc(*w, id, def, inertia);
  w->n = id + 1;
  if (out_id) *out_id = id;
  return DEM_OK;
}

dem_status dem_set_disc(dem_world* h, uint32_t id, const dem_disc_def* def) {
  WorldD* w = as_world(h);
  if (!w) return world_error(h);
  if (!def) return DEM_ERR_NULL;
  if (id >= w->n) return DEM_ERR_INDEX;
  if (w->halted != DEM_OK) return DEM_ERR_STATE;
  double inertia;
  const dem_status s = check_disc_def(*w, def, &inertia);
  if (s != DEM_OK) return s;
  write_disc(*w, id, def, inertia);
  return DEM_OK;
}

uint32_t dem_disc_count(const dem_world* h) {
  const WorldD* w = as_world(h);
  return w ? w->n : 0;
}

dem_status dem_get_disc(const dem_world* h, uint32_t id, dem_disc_state* out) {
  const WorldD* w = as_world(h);
  if (!w) return world_error(h);
  if (!out) return DEM_ERR_NULL;
  if (id >= w->n) return DEM_ERR_INDEX;
  const Body<double>& b = w->body[id];
  out->x = b.x;
  out->y = b.y;
  out->theta = w->theta[id];
  out->vx = b.vx;
  out->vy = b.vy;
  out->omega = b.w;
  out->ax = w->acc[id].x;
  out->ay = w->acc[id].y;
  out->alpha = w->acc[id].z;
  out->r = b.r;
  out->m = w->mass[id];
  out->inertia = w->inertia[id];
  return DEM_OK;
}

dem_status dem_get_wall(const dem_world* h, dem_wall wall, dem_wall_state* out) {
  const WorldD* w = as_world(h);
  if (!w) return world_error(h);
  if (!out) return DEM_ERR_NULL;
  if (static_cast<unsigned>(wall) >= static_cast<unsigned>(kWalls)) return DEM_ERR_INDEX;
  const Wall<double>& x = w->walls[wall];
  out->position = x.pos;
  out->ux = x.ux;
  out->uy = x.uy;
  out->fx = x.fx;
  out->fy = x.fy;
  out->present = x.present;
  return DEM_OK;
}

dem_status dem_set_wall_velocity(dem_world* h, dem_wall wall, double ux, double uy) {
  WorldD* w = as_world(h);
  if (!w) return world_error(h);
  if (static_cast<unsigned>(wall) >= static_cast<unsigned>(kWalls)) return DEM_ERR_INDEX;
  if (!fin(ux) || !fin(uy)) return DEM_ERR_NOT_FINITE;
  if (!w->walls[wall].present || w->phase != DEM_PHASE_IDLE) return DEM_ERR_STATE;
  w->walls[wall].ux = ux;
  w->walls[wall].uy = uy;
  ++w->epoch;
  return DEM_OK;
}

dem_rsa_def dem_default_rsa_def(void) {
  dem_rsa_def d;
  d.r = 1.0;
  d.m = 1.0;
  d.inertia = 0.0;
  d.max_failures = 1000;
  d.max_discs = DEM_MAX_DISCS;
  return d;
}

dem_status dem_fill_rsa(dem_world* h, const dem_rsa_def* def, uint32_t* out_added) {
  WorldD* w = as_world(h);
  if (!w) return world_error(h);
  if (!def) return DEM_ERR_NULL;
  if (w->halted != DEM_OK) return DEM_ERR_STATE;
  double inertia;
  const dem_status s = check_disc_constants(def->r, def->m, def->inertia, &inertia);
  if (s != DEM_OK) return s;
  if (def->max_failures == 0) return DEM_ERR_RANGE;
  if (w->p.periodic_x && !(2.0 * (2.0 * num_max(def->r, w->r_bound) + w->p.skin) < w->p.period))
    return DEM_ERR_GEOMETRY;
  return fill_rsa(*w, def->r, def->m, inertia, def->max_failures, def->max_discs, out_added);
}

dem_protocol_def dem_default_protocol_def(void) {
  dem_protocol_def d;
  d.target_width = 14.0;
  d.target_height = 14.0;
  d.compact_speed = 1.0;
  d.rest_speed = 1e-3;
  d.rest_max_time = 20.0;
  d.shear_speed = 5.0;
  return d;
}

dem_status dem_protocol_start(dem_world* h, const dem_protocol_def* def) {
  WorldD* w = as_world(h);
  if (!w) return world_error(h);
  if (!def) return DEM_ERR_NULL;
  if (w->halted != DEM_OK) return DEM_ERR_STATE;
  const double v[] = {def->target_width, def->target_height, def->compact_speed, def->rest_speed,
                      def->rest_max_time, def->shear_speed};
  for (double x : v)
    if (!fin(x)) return DEM_ERR_NOT_FINITE;
  if (!(def->target_width > 0.0) || !(def->target_height > 0.0) || !(def->compact_speed > 0.0) ||
      def->rest_speed < 0.0 || def->rest_max_time < 0.0)
    return DEM_ERR_RANGE;
  const Protocol<double> q{def->target_width, def->target_height, def->compact_speed,
                           def->rest_speed,   def->rest_max_time,  def->shear_speed};
  return protocol_start(*w, q);
}

dem_status dem_protocol_stop(dem_world* h) {
  WorldD* w = as_world(h);
  if (!w) return world_error(h);
  w->phase = DEM_PHASE_IDLE;
  w->phase_start = w->step;
  for (int k = 0; k < kWalls; ++k) w->walls[k].has_target = 0;
  ++w->epoch;
  return DEM_OK;
}

dem_phase dem_world_phase(const dem_world* h) {
  const WorldD* w = as_world(h);
  return w ? static_cast<dem_phase>(w->phase) : DEM_PHASE_IDLE;
}

uint64_t dem_phase_start_step(const dem_world* h) {
  const WorldD* w = as_world(h);
  return w ? w->phase_start : 0;
}

dem_status dem_step(dem_world* h, uint32_t n, uint32_t* out_done) {
  WorldD* w = as_world(h);
  if (out_done) *out_done = 0;
  if (!w) return world_error(h);
  if (w->halted != DEM_OK) return w->halted;  // nothing done
  uint32_t done = 0;
  dem_status s = DEM_OK;
  while (done < n) {
    s = world_step(*w);
    if (s == DEM_ERR_UNSTABLE) ++done;  // the step was taken; its result is not finite
    if (s != DEM_OK) break;
    ++done;
  }
  if (out_done) *out_done = done;
  return s;
}

dem_status dem_get_stats(const dem_world* h, dem_stats* out) {
  const WorldD* w = as_world(h);
  if (!w) return world_error(h);
  if (!out) return DEM_ERR_NULL;
  out->step = w->step;
  out->time = static_cast<double>(w->step) * w->p.dt;
  out->phase = static_cast<dem_phase>(w->phase);
  out->n_discs = w->n;
  out->n_contacts = w->n_contacts;
  out->n_wall_contacts = w->n_wall_contacts;
  out->n_sliding = w->n_sliding;
  out->n_pairs = w->np;
  out->n_rebuilds = w->n_rebuilds;
  const double ke = kinetic_energy(*w);
  double s2 = 0.0;
  for (uint32_t i = 0; i < w->n; ++i) s2 = num_max(s2, disc_speed2(w->body[i]));
  out->kinetic_energy = ke;
  out->max_speed = Num<double>::sqrt(s2);
  out->warnings = w->warnings;
  out->first_warning_step = w->first_warning_step;
  out->deep_overlap_step = w->warning_step[0];
  out->rest_timeout_step = w->warning_step[1];
  return DEM_OK;
}

dem_status dem_contact_next(const dem_world* h, dem_contact_cursor* cur, dem_contact* out) {
  const WorldD* w = as_world(h);
  if (!w) return world_error(h);
  if (!cur || !out) return DEM_ERR_NULL;
  if (cur->stamp == 0) {
    cur->stamp = w->epoch;
    cur->stage = 0;
    cur->index = 0;
  } else if (cur->stamp != w->epoch) {
    return DEM_ERR_STATE;
  }
  const dem_status ls = ensure_list(w);
  if (ls != DEM_OK) return ls;
  ContactGeom<double> g;
  if (cur->stage == 0) {
    while (cur->index < w->np) {
      const uint32_t k = cur->index++;
      double aj;
      if (!pair_contact(*w, k, &g, &aj)) continue;
      const PairIJ pr = w->pairs[w->cur][k];
      const Body<double>& a = w->body[pr.i];
      out->kind = DEM_CONTACT_DISC;
      out->i = pr.i;
      out->j = pr.j;
      out->cx = a.x + g.a * g.nx;
      out->cy = a.y + g.a * g.ny;
      out->nx = g.nx;
      out->ny = g.ny;
      out->overlap = g.h;
      out->fn = g.fn;
      out->fs = g.fs;
      out->sliding = (w->pair_flags[w->cur][k] & kSliding) ? 1 : 0;
      out->dissipation = w->pair_diss[w->cur][k];
      return DEM_OK;
    }
    cur->stage = 1;
    cur->index = 0;
  }
  if (cur->stage == 1) {
    while (cur->index < w->n * static_cast<uint32_t>(kWalls)) {
      const uint32_t i = cur->index / kWalls;
      const int k = static_cast<int>(cur->index % kWalls);
      ++cur->index;
      if (!wall_contact_geom(*w, i, k, &g)) continue;
      const Body<double>& b = w->body[i];
      out->kind = DEM_CONTACT_WALL;
      out->i = i;
      out->j = static_cast<uint32_t>(k);
      out->cx = b.x + g.a * g.nx;
      out->cy = b.y + g.a * g.ny;
      out->nx = g.nx;
      out->ny = g.ny;
      out->overlap = g.h;
      out->fn = g.fn;
      out->fs = g.fs;
      out->sliding = (w->wall_mask[i] & (16u << k)) ? 1 : 0;
      out->dissipation = w->wall_diss[i][k];
      return DEM_OK;
    }
    cur->stage = 2;
  }
  return DEM_END;
}

dem_status dem_reset_contact_dissipation(dem_world* h) {
  WorldD* w = as_world(h);
  if (!w) return world_error(h);
  for (uint32_t k = 0; k < w->np; ++k) w->pair_diss[w->cur][k] = 0.0;
  for (uint32_t i = 0; i < w->n; ++i)
    for (int k = 0; k < kWalls; ++k) w->wall_diss[i][k] = 0.0;
  ++w->epoch;
  return DEM_OK;
}

dem_status dem_get_stresses(const dem_world* h, dem_stress* out, uint32_t count) {
  const WorldD* w = as_world(h);
  if (!w) return world_error(h);
  if (!out && w->n > 0) return DEM_ERR_NULL;
  if (count < w->n) return DEM_ERR_BUFFER;
  const dem_status ls = ensure_list(w);
  if (ls != DEM_OK) return ls;
  disc_stresses(*w, out);
  return DEM_OK;
}

dem_status dem_get_box_stress(const dem_world* h, double out[4]) {
  const WorldD* w = as_world(h);
  if (!w) return world_error(h);
  if (!out) return DEM_ERR_NULL;
  box_stress(*w, out);
  return DEM_OK;
}

dem_status dem_get_ledger(const dem_world* h, dem_ledger* out) {
  const WorldD* w = as_world(h);
  if (!w) return world_error(h);
  if (!out) return DEM_ERR_NULL;
  const dem_status ls = ensure_list(w);
  if (ls != DEM_OK) return ls;
  const Ledger<double>& L = w->ledger;
  const bool on = L.started != 0;
  out->start_step = on ? L.start_step : w->step;
  out->e_kinetic = kinetic_energy(*w);
  out->e_elastic = elastic_energy(*w);
  out->e_initial = on ? L.e_initial : out->e_kinetic + out->e_elastic;
  out->w_walls = on ? L.w_walls : 0.0;
  out->d_friction_dd = on ? L.d_dd : 0.0;
  out->d_friction_dw = on ? L.d_dw : 0.0;
  out->d_viscous = on ? L.d_visc : 0.0;
  out->step_w_walls = on ? L.step_w_walls : 0.0;
  out->step_d_friction_dd = on ? L.step_d_dd : 0.0;
  out->step_d_friction_dw = on ? L.step_d_dw : 0.0;
  out->step_d_viscous = on ? L.step_d_visc : 0.0;
  out->e_residual = out->w_walls - (out->e_kinetic + out->e_elastic - out->e_initial) - out->d_friction_dd -
                    out->d_friction_dw - out->d_viscous;
  return DEM_OK;
}

dem_status dem_state_hash(const dem_world* h, uint64_t* out) {
  const WorldD* w = as_world(h);
  if (!w) return world_error(h);
  if (!out) return DEM_ERR_NULL;
  *out = state_hash(*w);
  return DEM_OK;
}

dem_status dem_snapshot_size(const dem_world* h, size_t* out) {
  const WorldD* w = as_world(h);
  if (!w) return world_error(h);
  if (!out) return DEM_ERR_NULL;
  *out = static_cast<size_t>(snapshot_size(*w));
  return DEM_OK;
}

dem_status dem_snapshot_save(const dem_world* h, void* buf, size_t cap, size_t* out_written) {
  const WorldD* w = as_world(h);
  if (!w) return world_error(h);
  if (!buf) return DEM_ERR_NULL;
  const uint64_t need = snapshot_size(*w);
  if (cap < need) return DEM_ERR_BUFFER;
  snapshot_write(*w, static_cast<uint8_t*>(buf), need);
  if (out_written) *out_written = static_cast<size_t>(need);
  return DEM_OK;
}

dem_status dem_snapshot_load(void* mem, size_t bytes, const void* snap, size_t len, dem_world** out) {
  if (!mem || !snap || !out) return DEM_ERR_NULL;
  if (bytes < sizeof(WorldD) || reinterpret_cast<uintptr_t>(mem) % alignof(WorldD) != 0) return DEM_ERR_BUFFER;
  const uint8_t* in = static_cast<const uint8_t*>(snap);
  dem_status s = snapshot_header(in, len);
  if (s != DEM_OK) return s;
  dem_params def;
  s = snapshot_params(in, len, &def);
  if (s != DEM_OK) return s;
  s = check_params(&def);
  if (s != DEM_OK) return DEM_ERR_CORRUPT;  // a checksummed snapshot with a bad definition
  WorldD& w = *static_cast<WorldD*>(mem);
  s = snapshot_read(w, in, len, false);  // checks everything, writes nothing
  if (s != DEM_OK) return s;
  w.magic = 0;
  w.number = enum_int(def.number);
  s = snapshot_read(w, in, len, true);
  if (s != DEM_OK) return s;  // cannot happen after the same pass succeeded
  params_from_def(w, w.def);
  w.cur = 0;
  reset_caches(w);
  w.magic = kWorldMagic;
  *out = reinterpret_cast<dem_world*>(&w);
  return DEM_OK;
}

int dem_fp_env_ok(void) { return fp_env_standard() ? 1 : 0; }

}  // extern "C"
