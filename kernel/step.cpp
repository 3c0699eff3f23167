// step.cpp - one step of docs/model.md: move (integrate.h), forces (pair_pass.h for the
// disc-disc contacts, wall_pass.h for the walls; the law itself is contact_law.h), then
// the protocol's phase transitions; and when the near-pair list is rebuilt.
//
// Canonical order of accumulation (so results do not depend on cell size or skin):
// every disc's force starts at zero, receives its disc-disc contacts in (i, j) order
// of the sorted near-pair list, then its wall contacts (left, right, bottom, top),
// then the viscous terms.
#include "step.h"

#include "disc_lanes.h"
#include "integrate.h"
#include "measure.h"
#include "neighbor.h"
#include "pair_pass.h"
#include "pair_pass_wide.h"
#include "pass_counts.h"
#include "protocol.h"
#include "wall_pass.h"

namespace dem {

namespace {

// ---- Step 1: the integrator on the world's level (SSE2 lanes or scalar) ----------------
// Discs [i0, i1); terms, lin, rot: integrate's (integrate.h).
template <class R, bool kLanes>
void integrate_dispatch(World<R>& w, uint32_t i0, uint32_t i1, R* terms, R* lin, R* rot) {
  const bool euler = w.p.integrator == DEM_INTEGRATOR_EULER;
#define DEM_INTEGRATE(E, P, U, L, G) integrate<R, E, P, U, L, G>(w, i0, i1, terms, lin, rot)
  if (any_glued(w)) {  // one scalar path (the same bits as the lanes)
    if (w.any_unforced) {
      if (w.p.periodic_x) euler ? DEM_INTEGRATE(true, true, true, false, true) : DEM_INTEGRATE(false, true, true, false, true);
      else euler ? DEM_INTEGRATE(true, false, true, false, true) : DEM_INTEGRATE(false, false, true, false, true);
    } else if (w.p.periodic_x) {
      euler ? DEM_INTEGRATE(true, true, false, false, true) : DEM_INTEGRATE(false, true, false, false, true);
    } else {
      euler ? DEM_INTEGRATE(true, false, false, false, true) : DEM_INTEGRATE(false, false, false, false, true);
    }
    return;
  }
  if (w.any_unforced) {  // first step after discs were added or changed
    if (w.p.periodic_x) euler ? DEM_INTEGRATE(true, true, true, kLanes, false) : DEM_INTEGRATE(false, true, true, kLanes, false);
    else euler ? DEM_INTEGRATE(true, false, true, kLanes, false) : DEM_INTEGRATE(false, false, true, kLanes, false);
  } else if (w.p.periodic_x) {
    euler ? DEM_INTEGRATE(true, true, false, kLanes, false) : DEM_INTEGRATE(false, true, false, kLanes, false);
  } else {
    euler ? DEM_INTEGRATE(true, false, false, kLanes, false) : DEM_INTEGRATE(false, false, false, kLanes, false);
  }
#undef DEM_INTEGRATE
}

template <class R>
void integrate_range(World<R>& w, uint32_t i0, uint32_t i1, R* terms, R* lin, R* rot) {
  *lin = *rot = R(0);
#if DEM_PAIR_AVX2
  if constexpr (Num<R>::kFloatingPoint) {  // whole blocks of discs in lanes (disc_lanes.h)
    if (w.simd >= kSimdAvx2 && !any_glued(w) && !w.any_unforced) i0 = integrate_wide(w, i0, i1, terms, lin, rot);
  }
#endif
#if DEM_PAIR_AVX512
  if constexpr (!Num<R>::kFloatingPoint) {  // fixed point: its AVX-512 lanes (fixed_lanes.h)
    if (w.simd == kSimdAvx512 && !any_glued(w) && !w.any_unforced) i0 = integrate_avx512(w, i0, i1, terms, lin, rot);
  }
#endif
  if (!DEM_TINY && w.simd >= kSimdSse2) integrate_dispatch<R, !DEM_TINY>(w, i0, i1, terms, lin, rot);
  else integrate_dispatch<R, false>(w, i0, i1, terms, lin, rot);
}

// ---- dem_step_joined (step.h) ----------------------------------------------------------
// How a step is taken: dem_step's (both false), or dem_step_joined's.
struct StepMode {
  bool joined;     // the list test after the kick; a failure found one kick on
  bool may_defer;  // joined, and not the call's last step: the finishing may wait for
                   // the next step's kick (joinable worlds)
};

// Whether this world's finishing can wait for the next kick: a double world on a lane
// level (joined_wide), no glued discs (their finishing loads the belts), and a phase in
// which protocol_update does nothing (the compaction's end may zero the accelerations;
// the rest phase's finishing also takes the largest speed).
template <class R>
bool joinable(const World<R>& w) {
#if DEM_PAIR_AVX2 && !DEM_TINY
  return Num<R>::kFloatingPoint && w.simd >= kSimdAvx2 && !any_glued(w) &&
         (w.phase == DEM_PHASE_SHEAR || w.phase == DEM_PHASE_IDLE);
#else
  (void)w;
  return false;
#endif
}

// ---- The parallel step's chunks (dem_step_parallel) ----------------------------------
// A stage (the kick and drift, the contact law, the finishing) runs as chunks of
// consecutive discs or pairs on the caller's executor; each chunk writes only its own
// discs' or pairs' data and its own ChunkPart; the serial code between the stages adds
// the chunks' results in the serial step's order. How the work is cut changes no bit.
constexpr uint32_t kMaxChunks = 64;
constexpr uint32_t kMinChunkItems = 256;  // below this a chunk costs more than it gives

template <class R>
union ChunkPart {  // one cache line per chunk: no false sharing between threads
  struct {
    PassCounts<R> pc;
    FinishOut<R> fin;
  } v;
  unsigned char line[64];
};
static_assert(sizeof(ChunkPart<double>) == 64 && sizeof(ChunkPart<Fixed>) == 64, "a chunk's results per cache line");

// A chunk of discs [d0, d1) in the owner-computes pair pass (pass_counts.h): its segment
// of the list [k0, k1), and its part of the pass (its work and list from k0 on, since a
// segment has at most k1 - k0 of either). Before the pass, list holds the n_cross discs
// j of its pairs that lie in later chunks.
template <class R>
union PairChunk {
  struct {
    PairOuts<R> out;
    uint32_t k0, k1, n_cross;
  } v;
  unsigned char line[64];
};
static_assert(sizeof(PairChunk<double>) == 64 && sizeof(PairChunk<Fixed>) == 64, "a chunk's part per cache line");

template <class R>
struct Par {
  const dem_executor* ex;
  uint32_t threads, min_items;  // read from *ex once: every stage of a step cuts alike
  ChunkPart<R>* parts;   // kMaxChunks
  PairChunk<R>* pairc;   // kMaxChunks
  uint32_t pair_chunks;  // the chunks of discs the kick and drift cut (pair_cross)
  R* terms;              // 2 per disc (integrate.h)
  PairOut<R>* f;         // 1 per near pair
  R* work;               // 1 per near pair
  uint32_t* list;        // 1 per near pair
  uint8_t* dirty;        // 1 per disc
};

// Chunk c of discs [d0, d1), run with the kick and drift (the list is not rebuilt before
// the pair pass): its segment of the list, its discs clean, and the discs j beyond d1 of
// its pairs, which the serial code then marks dirty (pass_counts.h).
template <class R>
void pair_cross(const World<R>& w, const Par<R>* par, uint32_t c, uint32_t d0, uint32_t d1) {
  const PairIJ* pairs = w.pairs[w.cur];
  PairChunk<R>& pk = par->pairc[c];
  const uint32_t k0 = first_pair_of(pairs, w.np, d0), k1 = first_pair_of(pairs, w.np, d1);
  for (uint32_t i = d0; i < d1; ++i) par->dirty[i] = 0;
  uint32_t* cross = par->list + k0;
  uint32_t n = 0;
  for (uint32_t k = k0; k < k1; ++k) {
    const uint32_t j = pairs[k].j;
    if (j >= d1) cross[n++] = j;
  }
  pk.v.out = PairOuts<R>{par->f, par->work + k0, par->list + k0, par->dirty, 0, 0};
  pk.v.k0 = k0;
  pk.v.k1 = k1;
  pk.v.n_cross = n;
}

template <class F>
struct ChunkTask {
  const F* f;
  uint32_t items, chunks;
};

template <class F>
void chunk_run(void* task, uint32_t c) {
  const ChunkTask<F>& t = *static_cast<const ChunkTask<F>*>(task);
  if (c >= t.chunks) return;
  const uint32_t b = static_cast<uint32_t>(uint64_t(t.items) * c / t.chunks);
  const uint32_t e = static_cast<uint32_t>(uint64_t(t.items) * (c + 1) / t.chunks);
  (*t.f)(c, b, e);
}

// Runs f(chunk, begin, end) over [0, items) in `chunks` chunks (0: as many as the items
// and threads call for); returns how many. One chunk runs here, without the executor.
template <class R, class F>
uint32_t run_chunks(const Par<R>& par, uint32_t items, const F& f, uint32_t chunks = 0) {
  if (chunks == 0) {
    const uint32_t threads = par.threads < kMaxChunks ? par.threads : kMaxChunks;
    chunks = (items + par.min_items - 1) / par.min_items;
    if (chunks > 4 * threads) chunks = 4 * threads;  // some slack for uneven chunks
    if (chunks > kMaxChunks) chunks = kMaxChunks;
    if (chunks < 1) chunks = 1;
  }
  ChunkTask<F> t{&f, items, chunks};
  if (chunks == 1) chunk_run<F>(&t, 0);
  else par.ex->run(&chunk_run<F>, &t, chunks, par.ex->user);
  return chunks;
}

// ---- Step 2: forces -------------------------------------------------------------------

// The disc-disc pass on the world's vector level (pair_pass.h).
// Pairs [k0, k1); kDefer: one chunk of the owner-computes pass (out: its part).
template <class R, bool kPeriodic, int kLaw, int kLever, int kFriction, bool kDefer>
void pair_pass(World<R>& w, PassCounts<R>* pc, uint32_t k0, uint32_t k1, PairOuts<R>* out) {
  if constexpr (Num<R>::kFloatingPoint) {
#if DEM_PAIR_AVX512
    if (w.simd == kSimdAvx512) {
      pair_pass_avx512<kPeriodic, kLaw, kLever, kFriction, kDefer>(w, pc, k0, k1, out);
      return;
    }
#endif
#if DEM_PAIR_AVX2
    if (w.simd == kSimdAvx2) {
      pair_pass_avx2<kPeriodic, kLaw, kLever, kFriction, kDefer>(w, pc, k0, k1, out);
      return;
    }
#endif
#if DEM_PAIR_SIMD
    if (w.simd == kSimdSse2) {
      if (w.n >= kPrefetchDiscs) pair_loop<v2d, R, kPeriodic, kLaw, kLever, kFriction, true, kDefer>(w, pc, k0, k1, out);
      else pair_loop<v2d, R, kPeriodic, kLaw, kLever, kFriction, false, kDefer>(w, pc, k0, k1, out);
      return;
    }
#endif
  }
#if DEM_PAIR_AVX512
  if constexpr (!Num<R>::kFloatingPoint && !kDefer) {  // the serial pass (pair_pass_avx512.cpp)
    if (w.simd == kSimdAvx512) {
      pair_pass_avx512_fixed<kPeriodic, kLaw, kLever, kFriction, kDefer>(w, pc, k0, k1, out);
      return;
    }
  }
#endif
  pair_loop<R, R, kPeriodic, kLaw, kLever, kFriction, false, kDefer>(w, pc, k0, k1, out);
}

// The finishing of discs [i0, i1) on the world's phase and level (no glued discs).
template <class R>
FinishOut<R> finish_range(World<R>& w, uint32_t i0, uint32_t i1) {
  const bool euler = w.p.integrator == DEM_INTEGRATOR_EULER;
  constexpr bool kLanes = !DEM_TINY;  // DEM_TINY: fixed point, which has no lanes
  const bool lanes = kLanes && w.simd >= kSimdSse2;
#if DEM_PAIR_AVX2
  if constexpr (Num<R>::kFloatingPoint) {  // whole blocks of discs in lanes (disc_lanes.h)
    if (w.simd >= kSimdAvx2 && w.phase != DEM_PHASE_REST) {
      double pred = 0.0;
      bool ok = true;
      i0 = finish_wide(w, i0, i1, &pred, &ok);
      const FinishOut<R> rest = euler ? finish_pass<R, true, false, kLanes>(w, i0, i1) : finish_pass<R, false, false, kLanes>(w, i0, i1);
      return finish_join(FinishOut<R>{pred, R(0), ok}, rest);
    }
  }
#endif
#if DEM_PAIR_AVX512
  if constexpr (!Num<R>::kFloatingPoint) {
    if (w.simd == kSimdAvx512 && w.phase != DEM_PHASE_REST) {
      R pred = R(0);
      bool ok = true;
      i0 = finish_avx512(w, i0, i1, &pred, &ok);
      const FinishOut<R> rest = euler ? finish_pass<R, true, false, kLanes>(w, i0, i1) : finish_pass<R, false, false, kLanes>(w, i0, i1);
      return finish_join(FinishOut<R>{pred, R(0), ok}, rest);
    }
  }
#endif
  if (w.phase == DEM_PHASE_REST) {
    if (lanes) return euler ? finish_pass<R, true, true, kLanes>(w, i0, i1) : finish_pass<R, false, true, kLanes>(w, i0, i1);
    return euler ? finish_pass<R, true, true, false>(w, i0, i1) : finish_pass<R, false, true, false>(w, i0, i1);
  }
  if (lanes) return euler ? finish_pass<R, true, false, kLanes>(w, i0, i1) : finish_pass<R, false, false, kLanes>(w, i0, i1);
  return euler ? finish_pass<R, true, false, false>(w, i0, i1) : finish_pass<R, false, false, false>(w, i0, i1);
}

// The left finishing of the last force pass (w.finish_pending) and this step's kick and
// drift, in one sweep of whole blocks (joined_wide) and the two passes over the rest:
// the same operations as finish_range then integrate_range. Returns the finishing's check.
template <class R>
bool joined_range(World<R>& w, R* lin, R* rot) {
  *lin = *rot = R(0);
  R pred = R(0);
  bool ok = true;
  uint32_t i0 = 0;
#if DEM_PAIR_AVX2 && !DEM_TINY
  if constexpr (Num<R>::kFloatingPoint) i0 = joined_wide(w, 0, w.n, &pred, &ok, lin, rot);
#endif
  const FinishOut<R> fo = finish_join(FinishOut<R>{pred, R(0), ok}, finish_range<R>(w, i0, w.n));
  integrate_dispatch<R, !DEM_TINY>(w, i0, w.n, nullptr, lin, rot);
  return finish_store(w, fo, false);
}

// The first contact whose rate-law dashpot is beyond its stability limit (the pass found
// one): disc pairs in (i, j) order, then walls; recorded in w.halt.
template <class R>
void find_stiff_contact(World<R>& w) {
  Halt<R>& hl = w.halt;
  hl.step = w.step;
  const R two = Num<R>::from_int(2);
  auto record = [&](bool wall, uint32_t i, uint32_t j, const Material<R>& m, R h, R inv_meff, R r_small,
                    R inv_meff_radius) {
    const R damp = m.rate_c * h;
    hl.wall = wall ? 1 : 0;
    hl.i = i;
    hl.j = j;
    hl.overlap = h;
    hl.ratio = damp * w.p.dt * inv_meff;
    hl.dt_max = two / (damp * inv_meff);
    hl.dt_max_radius = two / (m.rate_c * r_small * inv_meff_radius);
  };
  ContactGeom<R> g;
  R aj;
  if (w.p.disc.friction == DEM_FRICTION_RATE) {
    for (uint32_t k = 0; k < w.np; ++k) {
      if (!pair_contact(w, k, &g, &aj)) continue;
      const PairIJ pr = w.pairs[w.cur][k];
      const Body<R>& a = w.body[pr.i];
      const Body<R>& b = w.body[pr.j];
      const R inv_m = a.inv_mass + b.inv_mass;
      const R inv_meff = inv_m + g.a * g.a * a.inv_inertia + aj * aj * b.inv_inertia;
      if (!(w.p.disc.rate_c * g.h * w.p.dt * inv_meff > two)) continue;
      const R inv_radius = inv_m + a.r * a.r * a.inv_inertia + b.r * b.r * b.inv_inertia;
      record(false, pr.i, pr.j, w.p.disc, g.h, inv_meff, num_min(a.r, b.r), inv_radius);
      return;
    }
  }
  if (w.p.wall.friction == DEM_FRICTION_RATE) {
    for (uint32_t i = 0; i < w.n; ++i) {
      for (int k = 0; k < kWalls; ++k) {
        if (!wall_contact_geom(w, i, k, &g)) continue;
        const Body<R>& b = w.body[i];
        const R inv_meff = b.inv_mass + g.a * g.a * b.inv_inertia;
        if (!(w.p.wall.rate_c * g.h * w.p.dt * inv_meff > two)) continue;
        record(true, i, static_cast<uint32_t>(k), w.p.wall, g.h, inv_meff, b.r, b.inv_mass + b.r * b.r * b.inv_inertia);
        return;
      }
    }
  }
}

// The accumulators w.acc were zeroed by integrate(). Returns DEM_OK, DEM_ERR_UNSTABLE or
// DEM_ERR_TIMESTEP.
// par: the parallel step's chunks, or null for the serial step. mode: dem_step_joined's
// step may leave its finishing to the next step's kick (w.finish_pending), and a state
// its finishing finds not finite gets the next kick and drift before the halt, as when
// the joined sweep finds it (dem.h).
template <class R, bool kPeriodic, int kLaw, int kLever, int kFriction>
dem_status force_pass_t(World<R>& w, const Par<R>* par, StepMode mode) {
  for (int k = 0; k < kWalls; ++k) {
    w.walls[k].fx = R(0);
    w.walls[k].fy = R(0);
  }
  PassCounts<R> pc;
  pass_counts_zero(&pc);
  if (DEM_TINY || !par) {
    pair_pass<R, kPeriodic, kLaw, kLever, kFriction, false>(w, &pc, 0, w.np, nullptr);
  }
#if !DEM_TINY
  else {  // owner-computes in the kick and drift's chunks of discs (pass_counts.h)
    const uint32_t chunks = par->pair_chunks;
    for (uint32_t c = 0; c < chunks; ++c) {
      const PairChunk<R>& pk = par->pairc[c];
      for (uint32_t m = 0; m < pk.v.n_cross; ++m) par->dirty[pk.v.out.list[m]] = 1;
    }
    run_chunks(
        *par, w.n,
        [&w, par](uint32_t c, uint32_t, uint32_t) {
          PairChunk<R>& pk = par->pairc[c];
          PassCounts<R>* p = &par->parts[c].v.pc;
          pass_counts_zero(p);
          pair_pass<R, kPeriodic, kLaw, kLever, kFriction, true>(w, p, pk.v.k0, pk.v.k1, &pk.v.out);
        },
        chunks);  // the kick and drift's chunks, whose parts pair_cross filled
    for (uint32_t c = 0; c < chunks; ++c) pass_counts_merge(&pc, par->parts[c].v.pc);
    pair_fixup(w, chunks, [par](uint32_t c) -> const PairOuts<R>& { return par->pairc[c].v.out; }, &pc);
  }
#endif
  wall_pass<R, kPeriodic, kLaw, kLever>(w, &pc);
  w.n_contacts = pc.contacts;
  w.n_wall_contacts = pc.wall_contacts;
  w.n_sliding = pc.sliding;
  if (pc.deep) raise_warning(w, DEM_WARN_DEEP_OVERLAP);
  const bool euler = w.p.integrator == DEM_INTEGRATOR_EULER;
  bool ok = true;
  bool defer = false;
  if (any_glued(w)) {  // serial: the glued discs load their belt in disc order
    const FinishOut<R> fo = euler ? finish_pass<R, true, false, false, true>(w, 0, w.n)
                                  : finish_pass<R, false, false, false, true>(w, 0, w.n);
    ok = finish_store(w, fo, false);
  } else if (mode.may_defer && !par && !pc.stiff && joinable(w)) {
    defer = true;  // checked below, with the walls' work
  } else if (DEM_TINY || !par) {
    ok = finish_store(w, finish_range<R>(w, 0, w.n), w.phase == DEM_PHASE_REST);
  } else {
    const uint32_t chunks = run_chunks(*par, w.n, [&w, par](uint32_t c, uint32_t b, uint32_t e) {
      par->parts[c].v.fin = finish_range(w, b, e);
    });
    FinishOut<R> fo = par->parts[0].v.fin;
    for (uint32_t c = 1; c < chunks; ++c) fo = finish_join(fo, par->parts[c].v.fin);
    ok = finish_store(w, fo, w.phase == DEM_PHASE_REST);
  }
  // Ledger: friction of this step, and the work of the wall forces F_w (on the discs,
  // the opposite of the stored reaction, glued discs' forces included): the normal part
  // over the wall's actual move this step (a compaction stops exactly on its target),
  // the tangential part over the belt's travel u_t dt; and the kinetic energy a belt
  // gave the discs it released.
  Ledger<R>& L = w.ledger;
  R ww = pc.released_ke;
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
  drive_forces(w);
  // A step that halts here finishes now (the halt keeps the finishing's state).
  if (defer && !is_finite(ww)) {
    defer = false;
    ok = finish_store(w, finish_range<R>(w, 0, w.n), false);
  }
  w.finish_pending = defer ? 1 : 0;
  // The wall forces reach no disc check (a fixed-point overflow in their sums would
  // otherwise show only as NaN in the ledger and the readers).
  if (!(ok && is_finite(ww))) {
    if (mode.joined && !ok) {  // the state the joined sweep would have left
      R lin, rot;
      integrate_range<R>(w, 0, w.n, nullptr, &lin, &rot);
    }
    return DEM_ERR_UNSTABLE;
  }
  if (pc.stiff) {
    find_stiff_contact(w);
    return DEM_ERR_TIMESTEP;
  }
  return DEM_OK;
}

template <class R, bool kPeriodic, int kLaw, int kLever>
dem_status force_pass_f(World<R>& w, const Par<R>* par, StepMode mode) {
  if (DEM_TINY || w.p.disc.friction == DEM_FRICTION_COULOMB) return force_pass_t<R, kPeriodic, kLaw, kLever, kCoulomb>(w, par, mode);
  return force_pass_t<R, kPeriodic, kLaw, kLever, DEM_TINY ? kCoulomb : kAnyLaw>(w, par, mode);
}

template <class R>
dem_status force_pass(World<R>& w, const Par<R>* par, StepMode mode) {
  const bool per = w.p.periodic_x != 0;
#if DEM_TINY  // the paper's laws only (world.h)
  return per ? force_pass_f<R, true, 0, 0>(w, par, mode) : force_pass_f<R, false, 0, 0>(w, par, mode);
#else
  const bool hertz = w.p.normal_law == DEM_NORMAL_HERTZ;
  const bool contact = w.p.lever == DEM_LEVER_CONTACT;
  if (per) {
    if (hertz) return contact ? force_pass_f<R, true, 1, 1>(w, par, mode) : force_pass_f<R, true, 1, 0>(w, par, mode);
    return contact ? force_pass_f<R, true, 0, 1>(w, par, mode) : force_pass_f<R, true, 0, 0>(w, par, mode);
  }
  if (hertz) return contact ? force_pass_f<R, false, 1, 1>(w, par, mode) : force_pass_f<R, false, 1, 0>(w, par, mode);
  return contact ? force_pass_f<R, false, 0, 1>(w, par, mode) : force_pass_f<R, false, 0, 0>(w, par, mode);
#endif
}

// Whether a wall moved a quarter of the skin since the last rebuild (the near-wall list
// assumes it did not). kComing: the test is made before the step's move, which counts.
template <bool kComing, class R>
bool walls_moved(const World<R>& w) {
  const R lim = w.skin_used * Num<R>::from_ratio(1, 4);
  for (int k = 0; k < kWalls; ++k) {
    const R d = w.walls[k].pos - w.wall_at_build[k];
    R coming = R(0);
    if constexpr (kComing) {
      const R u = (k == DEM_WALL_LEFT || k == DEM_WALL_RIGHT) ? w.walls[k].ux : w.walls[k].uy;
      coming = Num<R>::abs(u * w.p.dt);
    }
    if (!(Num<R>::abs(d) + coming < lim)) return true;
  }
  return false;
}

template <class R>
dem_status world_step_t(World<R>& w, Par<R>* par, StepMode mode) {
  if (w.halted != DEM_OK) return w.halted;
  // The list holds every pair closer than r_i + r_j + skin at the rebuild; it stays
  // complete while no disc has moved half the skin (travel bounds every disc's
  // displacement: the sum of each step's largest move; when it reaches the limit, the
  // displacements themselves are measured, and the list kept while they are smaller).
  // dem_step's step tests before its kick, on the coming move (a refused rebuild leaves
  // the world as it was); dem_step_joined's after it, on the moved discs (its largest
  // move may be known only from the joined sweep), but for its world's first step.
  const bool after = mode.joined && w.ledger.started;
  if (!after &&
      (!w.list_valid || walls_moved<true>(w) || (!(w.travel + w.next_move < w.rebuild_limit) && !list_recheck(w)))) {
    const dem_status s = rebuild_pairs(w);
    if (s != DEM_OK) return s;
    ++w.n_rebuilds;  // counted here: a reader's rebuild of a stale list is not a step's
  }
  if (!w.ledger.started) ledger_start(w);  // after the rebuild: every contact is listed
  R lin, rot;
  if (w.finish_pending) {  // dem_step_joined: the last step's finishing joined to this kick
    w.finish_pending = 0;
    if (!joined_range(w, &lin, &rot)) {
      // The last step's state is not finite: halted at it, one kick and drift on, as
      // when its own finishing finds it (force_pass_t); this step is not taken.
      w.halted = DEM_ERR_UNSTABLE;
      w.halt.step = w.step;
      return w.halted;
    }
    drive_kick(w);  // the top wall as a body (glued discs, which follow it, take no joined sweep)
  } else if (!par) {
    drive_kick(w);  // the top wall as a body: its velocity first, as the discs'
    integrate_range<R>(w, 0, w.n, nullptr, &lin, &rot);
  } else {
    drive_kick(w);  // the kick and drift in chunks of discs, their viscous terms summed in disc order
    par->pair_chunks = run_chunks(*par, w.n, [&w, par](uint32_t c, uint32_t b, uint32_t e) {
      R l, r;
      integrate_range(w, b, e, par->terms, &l, &r);
      pair_cross(w, par, c, b, e);
    });
    integrate_sum(par->terms, w.n, &lin, &rot);
  }
  integrate_ledger(w, lin, rot);
  w.any_unforced = 0;
  w.travel = w.travel + w.next_move;
  move_walls(w);
  ++w.step;
  ++w.epoch;
  if (after && (!w.list_valid || walls_moved<false>(w) || (!(w.travel < w.rebuild_limit) && !list_recheck(w)))) {
    const dem_status s = rebuild_pairs(w);
    if (s != DEM_OK) {  // too late to refuse the step: the world halts, kicked (dem.h)
      w.halted = s;
      w.halt.step = w.step;
      return s;
    }
    ++w.n_rebuilds;
  }
  const dem_status fs = force_pass(w, par, mode);
  if (fs != DEM_OK) {
    w.halted = fs;
    if (fs != DEM_ERR_TIMESTEP) w.halt.step = w.step;
    return w.halted;
  }
  protocol_update(w);
  return DEM_OK;
}

// The scratch of the parallel step, each part 64-aligned from a 64-aligned start: the
// chunks' results and pair parts, the discs' terms, the pairs' forces, work and list,
// the discs' dirty flags.
struct ParLayout {
  uint64_t pairc, terms, f, work, list, dirty, bytes;
};

template <class R>
ParLayout par_layout(const World<R>& w) {
  ParLayout l;
  l.pairc = round64(uint64_t(kMaxChunks) * sizeof(ChunkPart<R>));
  l.terms = round64(l.pairc + uint64_t(kMaxChunks) * sizeof(PairChunk<R>));
  l.f = round64(l.terms + uint64_t(w.cap.discs) * 2 * sizeof(R));
  l.work = round64(l.f + uint64_t(w.cap.pairs) * sizeof(PairOut<R>));
  l.list = round64(l.work + uint64_t(w.cap.pairs) * sizeof(R));
  l.dirty = round64(l.list + uint64_t(w.cap.pairs) * sizeof(uint32_t));
  l.bytes = round64(l.dirty + w.cap.discs) + 64;  // + 64: the alignment
  return l;
}

}  // namespace

template <class R>
dem_status world_step(World<R>& w) {
  return world_step_t<R>(w, nullptr, StepMode{false, false});
}

template <class R>
dem_status world_step_joined(World<R>& w, bool more) {
  return world_step_t<R>(w, nullptr, StepMode{true, more});
}

template <class R>
uint64_t step_scratch_bytes(const World<R>& w) {
  return par_layout(w).bytes;
}

template <class R>
dem_status world_step_parallel(World<R>& w, const dem_executor& ex, void* scratch) {
#if DEM_TINY  // no parallel step in this build (world.h)
  (void)ex;
  (void)scratch;
  return w.halted != DEM_OK ? w.halted : DEM_ERR_STATE;
#else
  const ParLayout l = par_layout(w);
  unsigned char* base = static_cast<unsigned char*>(scratch);
  base += (64 - reinterpret_cast<uintptr_t>(base) % 64) % 64;
  Par<R> par;
  par.ex = &ex;
  par.threads = ex.threads;
  par.min_items = ex.min_items ? ex.min_items : kMinChunkItems;
  par.parts = reinterpret_cast<ChunkPart<R>*>(base);
  par.pairc = reinterpret_cast<PairChunk<R>*>(base + l.pairc);
  par.pair_chunks = 0;
  par.terms = reinterpret_cast<R*>(base + l.terms);
  par.f = reinterpret_cast<PairOut<R>*>(base + l.f);
  par.work = reinterpret_cast<R*>(base + l.work);
  par.list = reinterpret_cast<uint32_t*>(base + l.list);
  par.dirty = base + l.dirty;
  return world_step_t<R>(w, &par, StepMode{false, false});
#endif
}

template dem_status world_step<double>(World<double>&);
template dem_status world_step<Fixed>(World<Fixed>&);
template dem_status world_step_joined<double>(World<double>&, bool);
template dem_status world_step_joined<Fixed>(World<Fixed>&, bool);
template uint64_t step_scratch_bytes<double>(const World<double>&);
template uint64_t step_scratch_bytes<Fixed>(const World<Fixed>&);
template dem_status world_step_parallel<double>(World<double>&, const dem_executor&, void*);
template dem_status world_step_parallel<Fixed>(World<Fixed>&, const dem_executor&, void*);

}  // namespace dem
