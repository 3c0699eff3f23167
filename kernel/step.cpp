// step.cpp - one step of docs/model.md: move (integrate.h), forces (pair_pass.h for the
// disc-disc contacts, wall_pass.h for the walls; the law itself is contact_law.h), then
// the protocol's phase transitions; and when the near-pair list is rebuilt.
//
// Canonical order of accumulation (so results do not depend on cell size or skin):
// every disc's force starts at zero, receives its disc-disc contacts in (i, j) order
// of the sorted near-pair list, then its wall contacts (left, right, bottom, top),
// then the viscous terms.
#include "step.h"

#include "integrate.h"
#include "measure.h"
#include "neighbor.h"
#include "pair_pass.h"
#include "pair_pass_avx2.h"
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
  if (!DEM_TINY && w.simd >= kSimdSse2) integrate_dispatch<R, !DEM_TINY>(w, i0, i1, terms, lin, rot);
  else integrate_dispatch<R, false>(w, i0, i1, terms, lin, rot);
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

template <class R>
struct Par {
  const dem_executor* ex;
  uint32_t min_items;
  ChunkPart<R>* parts;  // kMaxChunks
  R* terms;             // 2 per disc (integrate.h)
  PairOuts<R> outs;     // 1 per near pair (pass_counts.h)
};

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

// Runs f(chunk, begin, end) over [0, items) in chunks; returns how many. One chunk runs
// here, without the executor.
template <class R, class F>
uint32_t run_chunks(const Par<R>& par, uint32_t items, const F& f) {
  const uint32_t threads = par.ex->threads < kMaxChunks ? par.ex->threads : kMaxChunks;
  uint32_t chunks = (items + par.min_items - 1) / par.min_items;
  if (chunks > 4 * threads) chunks = 4 * threads;  // some slack for uneven chunks
  if (chunks > kMaxChunks) chunks = kMaxChunks;
  if (chunks < 1) chunks = 1;
  ChunkTask<F> t{&f, items, chunks};
  if (chunks == 1) chunk_run<F>(&t, 0);
  else par.ex->run(&chunk_run<F>, &t, chunks, par.ex->user);
  return chunks;
}

// ---- Step 2: forces -------------------------------------------------------------------

// The disc-disc pass on the world's vector level (pair_pass.h).
// Pairs [k0, k1); kDefer: their forces to out (pair_scatter_j and _i add them).
template <class R, bool kPeriodic, int kLaw, int kLever, int kFriction, bool kDefer>
void pair_pass(World<R>& w, PassCounts<R>* pc, uint32_t k0, uint32_t k1, const PairOuts<R>* out) {
  if constexpr (Num<R>::kFloatingPoint) {
#if DEM_PAIR_AVX2
    if (w.simd == kSimdAvx2) {
      pair_pass_avx2<kPeriodic, kLaw, kLever, kFriction, kDefer>(w, pc, k0, k1, out);
      return;
    }
#endif
#if DEM_PAIR_SIMD
    if (w.simd == kSimdSse2) {
      constexpr uint32_t kPrefetchDiscs = 8192;
      if (w.n >= kPrefetchDiscs) pair_loop<v2d, R, kPeriodic, kLaw, kLever, kFriction, true, kDefer>(w, pc, k0, k1, out);
      else pair_loop<v2d, R, kPeriodic, kLaw, kLever, kFriction, false, kDefer>(w, pc, k0, k1, out);
      return;
    }
#endif
  }
  pair_loop<R, R, kPeriodic, kLaw, kLever, kFriction, false, kDefer>(w, pc, k0, k1, out);
}

// The finishing of discs [i0, i1) on the world's phase and level (no glued discs).
template <class R>
FinishOut<R> finish_range(World<R>& w, uint32_t i0, uint32_t i1) {
  const bool euler = w.p.integrator == DEM_INTEGRATOR_EULER;
  constexpr bool kLanes = !DEM_TINY;  // DEM_TINY: fixed point, which has no lanes
  const bool lanes = kLanes && w.simd >= kSimdSse2;
  if (w.phase == DEM_PHASE_REST) {
    if (lanes) return euler ? finish_pass<R, true, true, kLanes>(w, i0, i1) : finish_pass<R, false, true, kLanes>(w, i0, i1);
    return euler ? finish_pass<R, true, true, false>(w, i0, i1) : finish_pass<R, false, true, false>(w, i0, i1);
  }
  if (lanes) return euler ? finish_pass<R, true, false, kLanes>(w, i0, i1) : finish_pass<R, false, false, kLanes>(w, i0, i1);
  return euler ? finish_pass<R, true, false, false>(w, i0, i1) : finish_pass<R, false, false, false>(w, i0, i1);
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
// par: the parallel step's chunks, or null for the serial step.
template <class R, bool kPeriodic, int kLaw, int kLever, int kFriction>
dem_status force_pass_t(World<R>& w, const Par<R>* par) {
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
  else {  // the law in chunks of pairs, then their forces added in list order
    const uint32_t chunks = run_chunks(*par, w.np, [&w, par](uint32_t c, uint32_t b, uint32_t e) {
      PassCounts<R>* p = &par->parts[c].v.pc;
      pass_counts_zero(p);
      pair_pass<R, kPeriodic, kLaw, kLever, kFriction, true>(w, p, b, e, &par->outs);
    });
    for (uint32_t c = 0; c < chunks; ++c) pass_counts_merge(&pc, par->parts[c].v.pc);
    pair_scatter_j(w, par->outs, &pc);
    run_chunks(*par, w.n, [&w, par](uint32_t, uint32_t b, uint32_t e) {  // chunks of discs i
      const PairIJ* pairs = w.pairs[w.cur];
      pair_scatter_i(w, par->outs, first_pair_of(pairs, w.np, b), first_pair_of(pairs, w.np, e));
    });
  }
#endif
  wall_pass<R, kPeriodic, kLaw, kLever>(w, &pc);
  w.n_contacts = pc.contacts;
  w.n_wall_contacts = pc.wall_contacts;
  w.n_sliding = pc.sliding;
  if (pc.deep) raise_warning(w, DEM_WARN_DEEP_OVERLAP);
  const bool euler = w.p.integrator == DEM_INTEGRATOR_EULER;
  bool ok;
  if (any_glued(w)) {  // serial: the glued discs load their belt in disc order
    const FinishOut<R> fo = euler ? finish_pass<R, true, false, false, true>(w, 0, w.n)
                                  : finish_pass<R, false, false, false, true>(w, 0, w.n);
    ok = finish_store(w, fo, false);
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
  // The wall forces reach no disc check (a fixed-point overflow in their sums would
  // otherwise show only as NaN in the ledger and the readers).
  if (!(ok && is_finite(ww))) return DEM_ERR_UNSTABLE;
  if (pc.stiff) {
    find_stiff_contact(w);
    return DEM_ERR_TIMESTEP;
  }
  return DEM_OK;
}

template <class R, bool kPeriodic, int kLaw, int kLever>
dem_status force_pass_f(World<R>& w, const Par<R>* par) {
  if (DEM_TINY || w.p.disc.friction == DEM_FRICTION_COULOMB) return force_pass_t<R, kPeriodic, kLaw, kLever, kCoulomb>(w, par);
  return force_pass_t<R, kPeriodic, kLaw, kLever, DEM_TINY ? kCoulomb : kAnyLaw>(w, par);
}

template <class R>
dem_status force_pass(World<R>& w, const Par<R>* par) {
  const bool per = w.p.periodic_x != 0;
#if DEM_TINY  // the paper's laws only (world.h)
  return per ? force_pass_f<R, true, 0, 0>(w, par) : force_pass_f<R, false, 0, 0>(w, par);
#else
  const bool hertz = w.p.normal_law == DEM_NORMAL_HERTZ;
  const bool contact = w.p.lever == DEM_LEVER_CONTACT;
  if (per) {
    if (hertz) return contact ? force_pass_f<R, true, 1, 1>(w, par) : force_pass_f<R, true, 1, 0>(w, par);
    return contact ? force_pass_f<R, true, 0, 1>(w, par) : force_pass_f<R, true, 0, 0>(w, par);
  }
  if (hertz) return contact ? force_pass_f<R, false, 1, 1>(w, par) : force_pass_f<R, false, 1, 0>(w, par);
  return contact ? force_pass_f<R, false, 0, 1>(w, par) : force_pass_f<R, false, 0, 0>(w, par);
#endif
}

}  // namespace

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

namespace {

template <class R>
dem_status world_step_t(World<R>& w, const Par<R>* par) {
  if (w.halted != DEM_OK) return w.halted;
  // The list holds every pair closer than r_i + r_j + skin at the rebuild; it stays
  // complete while no disc has moved half the skin (travel bounds every disc's
  // displacement: the sum of each step's largest move).
  if (!w.list_valid || !(w.travel + w.next_move < w.rebuild_limit) || walls_moved(w)) {
    const dem_status s = rebuild_pairs(w);
    if (s != DEM_OK) return s;
    ++w.n_rebuilds;  // counted here: a reader's rebuild of a stale list is not a step's
  }
  if (!w.ledger.started) ledger_start(w);  // after the rebuild: every contact is listed
  drive_kick(w);  // the top wall as a body: its velocity first, as the discs'
  R lin, rot;
  if (!par) {
    integrate_range<R>(w, 0, w.n, nullptr, &lin, &rot);
  } else {  // the kick and drift in chunks of discs, their viscous terms summed in disc order
    run_chunks(*par, w.n, [&w, par](uint32_t, uint32_t b, uint32_t e) {
      R l, r;
      integrate_range(w, b, e, par->terms, &l, &r);
    });
    integrate_sum(par->terms, w.n, &lin, &rot);
  }
  integrate_ledger(w, lin, rot);
  w.any_unforced = 0;
  w.travel = w.travel + w.next_move;
  move_walls(w);
  ++w.step;
  ++w.epoch;
  const dem_status fs = force_pass(w, par);
  if (fs != DEM_OK) {
    w.halted = fs;
    if (fs != DEM_ERR_TIMESTEP) w.halt.step = w.step;
    return w.halted;
  }
  protocol_update(w);
  return DEM_OK;
}

// The scratch of the parallel step: the chunks' results, the discs' terms, the pairs'
// forces, each 64-aligned from a 64-aligned start.
template <class R>
uint64_t par_layout(const World<R>& w, uint64_t* terms_at, uint64_t* outs_at, uint64_t* work_at) {
  *terms_at = round64(uint64_t(kMaxChunks) * sizeof(ChunkPart<R>));
  *outs_at = round64(*terms_at + uint64_t(w.cap.discs) * 2 * sizeof(R));
  *work_at = round64(*outs_at + uint64_t(w.cap.pairs) * sizeof(PairOut<R>));
  return round64(*work_at + uint64_t(w.cap.pairs) * sizeof(R)) + 64;  // + 64: the alignment
}

}  // namespace

template <class R>
dem_status world_step(World<R>& w) {
  return world_step_t<R>(w, nullptr);
}

template <class R>
uint64_t step_scratch_bytes(const World<R>& w) {
  uint64_t t, o, k;
  return par_layout(w, &t, &o, &k);
}

template <class R>
dem_status world_step_parallel(World<R>& w, const dem_executor& ex, void* scratch) {
#if DEM_TINY  // no parallel step in this build (world.h)
  (void)ex;
  (void)scratch;
  return w.halted != DEM_OK ? w.halted : DEM_ERR_STATE;
#else
  uint64_t terms_at, outs_at, work_at;
  par_layout(w, &terms_at, &outs_at, &work_at);
  unsigned char* base = static_cast<unsigned char*>(scratch);
  base += (64 - reinterpret_cast<uintptr_t>(base) % 64) % 64;
  Par<R> par;
  par.ex = &ex;
  par.min_items = ex.min_items ? ex.min_items : kMinChunkItems;
  par.parts = reinterpret_cast<ChunkPart<R>*>(base);
  par.terms = reinterpret_cast<R*>(base + terms_at);
  par.outs.f = reinterpret_cast<PairOut<R>*>(base + outs_at);
  par.outs.work = reinterpret_cast<R*>(base + work_at);
  return world_step_t<R>(w, &par);
#endif
}

template dem_status world_step<double>(World<double>&);
template dem_status world_step<Fixed>(World<Fixed>&);
template uint64_t step_scratch_bytes<double>(const World<double>&);
template uint64_t step_scratch_bytes<Fixed>(const World<Fixed>&);
template dem_status world_step_parallel<double>(World<double>&, const dem_executor&, void*);
template dem_status world_step_parallel<Fixed>(World<Fixed>&, const dem_executor&, void*);

}  // namespace dem
