// prepare.cpp - random sequential addition and the consolidation/shear protocol.
#include "prepare.h"

#include "neighbor.h"
#include "step.h"

namespace dem {

namespace {

constexpr uint32_t kNone = 0xffffffffu;

struct RsaGrid {
  int32_t ncx, ncy;
};

template <class R>
inline int32_t rsa_cell(R v, R origin, R inv, int32_t n) {
  const R t = (v - origin) * inv;
  if (!(t >= R(0))) return 0;
  if (!(t < Num<R>::from_int(n))) return n - 1;
  return static_cast<int32_t>(Num<R>::to_int(t));
}

}  // namespace

template <class R>
void disc_init(World<R>& w, uint32_t i, R x, R y, R r, R m, R inertia) {
  Body<R>& b = w.body[i];
  b.x = x;
  b.y = y;
  b.vx = R(0);
  b.vy = R(0);
  b.omega = R(0);
  b.r = r;
  b.inv_mass = Num<R>::from_int(1) / m;
  b.inv_inertia = Num<R>::from_int(1) / inertia;
  w.acc[i] = Vec3<R>{R(0), R(0), R(0), R(0)};  // and theta = 0
  w.mass[i] = m;
  w.inertia[i] = inertia;
  for (int k = 0; k < kWalls; ++k) {
    w.wall_fs[i][k] = R(0);
    w.wall_diss[i][k] = R(0);
  }
  w.wall_mask[i] = 0;
  if (i >= w.n) w.glued[i] = 0;  // a new disc is free; a replaced one keeps its belt
  w.unforced[i] = 1;  // its a = 0 holds no viscous force: the ledger must not book one
  w.any_unforced = 1;
}

template <class R>
dem_status fill_rsa(World<R>& w, const RsaSizes<R>& sizes, uint32_t max_failures, uint32_t max_discs,
                    uint32_t* out_added) {
  const bool per = w.p.periodic_x != 0;
  const R x0 = w.walls[DEM_WALL_LEFT].pos, x1 = w.walls[DEM_WALL_RIGHT].pos;
  const R y0 = w.walls[DEM_WALL_BOTTOM].pos, y1 = w.walls[DEM_WALL_TOP].pos;
  const R lx = x1 - x0, ly = y1 - y0;
  const R period = w.p.period, half = period * Num<R>::from_ratio(1, 2);
  const uint32_t n0 = w.n;

  // Grid: any disc that can overlap a new one is in a neighbouring cell.
  const R r_new = sizes.r_max;  // the largest new disc (the one radius without a table)
  const R rmax = num_max(w.r_bound, r_new);
  R c = (r_new + rmax) * Num<R>::from_ratio(1048577, 1048576);
  int32_t ncx, ncy;
  for (;;) {
    const int64_t gx = per ? num_max<int64_t>(1, Num<R>::to_int(lx / c)) : Num<R>::to_int(lx / c) + 1;
    const int64_t gy = Num<R>::to_int(ly / c) + 1;
    // Both below 2^30 before their product is taken (it then fits an int64): a box of any
    // size grows the cells until they fit.
    if (gx < 0x40000000 && gy < 0x40000000 && gx * gy <= static_cast<int64_t>(w.cap.cells)) {
      ncx = static_cast<int32_t>(gx);
      ncy = static_cast<int32_t>(gy);
      break;
    }
    c = c * Num<R>::from_ratio(3, 2);
  }
  if (per && !(Num<R>::from_int(2) * (r_new + rmax) < period)) return DEM_ERR_GEOMETRY;
  const R inv_cx = per ? Num<R>::from_int(ncx) / lx : Num<R>::from_int(1) / c;
  const R inv_cy = Num<R>::from_int(1) / c;
  // Linked lists per cell: head in cell_start, next in cell_disc (scratch arrays).
  uint32_t* head = w.cell_start;
  uint32_t* next = w.cell_disc;
  const uint32_t ncells = static_cast<uint32_t>(ncx) * static_cast<uint32_t>(ncy);
  for (uint32_t k = 0; k < ncells; ++k) head[k] = kNone;
  auto insert = [&](uint32_t id, R x, R y) {
    const uint32_t cell = static_cast<uint32_t>(rsa_cell(x, x0, inv_cx, ncx)) +
                          static_cast<uint32_t>(rsa_cell(y, y0, inv_cy, ncy)) * static_cast<uint32_t>(ncx);
    next[id] = head[cell];
    head[cell] = id;
  };
  for (uint32_t i = 0; i < n0; ++i) insert(i, w.body[i].x, w.body[i].y);

  int32_t xoff[3] = {-1, 0, 1};
  int nxoff = 3;
  if (per && ncx == 1) {
    xoff[0] = 0;
    nxoff = 1;
  } else if (per && ncx == 2) {
    xoff[0] = 0;
    xoff[1] = 1;
    nxoff = 2;
  }

  // Accepted centres go to the scratch columns rsa_x/rsa_y beyond n, their radii to
  // mass[] beyond n (not state yet).
  Rng rng = w.rng;
  uint32_t added = 0, failures = 0;
  while (failures < max_failures && added < max_discs) {
    // With a table the radius is drawn first (one more draw per throw; without a table
    // the sequence of draws is the monodisperse one).
    const R r = sizes.table ? Num<R>::from_double(sizes.table[rng_next(&rng) % sizes.n_table]) : sizes.r;
    const R x = x0 + Num<R>::unit(rng_next(&rng)) * lx;
    const R y = y0 + Num<R>::unit(rng_next(&rng)) * ly;
    bool ok = (y - r >= y0) && (y + r <= y1);
    if (!per) ok = ok && (x - r >= x0) && (x + r <= x1);
    if (ok) {
      const int32_t cx = rsa_cell(x, x0, inv_cx, ncx), cy = rsa_cell(y, y0, inv_cy, ncy);
      for (int32_t dy = -1; dy <= 1 && ok; ++dy) {
        const int32_t yy = cy + dy;
        if (yy < 0 || yy >= ncy) continue;
        for (int k = 0; k < nxoff && ok; ++k) {
          int32_t xx = cx + xoff[k];
          if (per) {
            if (xx < 0) xx += ncx;
            if (xx >= ncx) xx -= ncx;
          } else if (xx < 0 || xx >= ncx) {
            continue;
          }
          for (uint32_t j = head[static_cast<uint32_t>(xx) + static_cast<uint32_t>(yy) * static_cast<uint32_t>(ncx)];
               j != kNone; j = next[j]) {
            const R xj = j < n0 ? w.body[j].x : w.rsa_x[j];
            const R yj = j < n0 ? w.body[j].y : w.rsa_y[j];
            const R rj = j < n0 ? w.body[j].r : w.mass[j];
            R dx = xj - x;
            if (per) dx = wrap_dx(dx, period, half);
            const R dyy = yj - y;
            const R rs = r + rj;
            if (dx * dx + dyy * dyy < rs * rs) {
              ok = false;
              break;
            }
          }
        }
      }
    }
    if (!ok) {
      ++failures;
      continue;
    }
    if (n0 + added >= w.cap.discs) return DEM_ERR_CAPACITY;  // nothing committed yet
    const uint32_t id = n0 + added;
    w.rsa_x[id] = x;
    w.rsa_y[id] = y;
    w.mass[id] = r;
    insert(id, x, y);
    ++added;
    failures = 0;
  }

  // Number the new discs in space order: bands of height 2 r_max from the bottom, left
  // to right within a band (a counting sort on the band, then insertion sort on x).
  // This keeps neighbours close in memory; RSA acceptance order has no meaning.
  // The order is (band, x, acceptance index); the grid's capacity only decides how it is
  // computed: a counting sort on the bands when their counters fit the cell scratch,
  // else a heapsort on the same total order (the same numbering either way).
  const R inv_band = Num<R>::from_int(1) / (r_new + r_new);
  const int64_t nbands64 = Num<R>::to_int(ly * inv_band) + 1;
  uint32_t* order = w.cell_of;  // order[k]: index (offset from n0) of the k-th disc
  if (nbands64 > static_cast<int64_t>(w.cap.cells)) {
    const int32_t nb = nbands64 > 0x7fffffff ? 0x7fffffff : static_cast<int32_t>(nbands64);
    for (uint32_t k = 0; k < added; ++k) {
      w.cell_disc[n0 + k] = static_cast<uint32_t>(rsa_cell(w.rsa_y[n0 + k], y0, inv_band, nb));
      order[k] = k;
    }
    auto before = [&](uint32_t a, uint32_t b) {  // (band, x, index) of a < that of b
      const uint32_t ba = w.cell_disc[n0 + a], bb = w.cell_disc[n0 + b];
      if (ba != bb) return ba < bb;
      const R xa = w.rsa_x[n0 + a], xb = w.rsa_x[n0 + b];
      if (xa < xb) return true;
      if (xb < xa) return false;
      return a < b;
    };
    auto sift = [&](uint32_t root, uint32_t end) {
      for (;;) {
        uint32_t child = 2 * root + 1;
        if (child >= end) return;
        if (child + 1 < end && before(order[child], order[child + 1])) ++child;
        if (!before(order[root], order[child])) return;
        const uint32_t t = order[root];
        order[root] = order[child];
        order[child] = t;
        root = child;
      }
    };
    for (uint32_t k = added / 2; k-- > 0;) sift(k, added);
    for (uint32_t end = added; end > 1; --end) {
      const uint32_t t = order[0];
      order[0] = order[end - 1];
      order[end - 1] = t;
      sift(0, end - 1);
    }
  } else {
  const int32_t nbands = static_cast<int32_t>(nbands64);
  uint32_t* count = w.cell_start;  // nbands + 1 entries
  for (int32_t b = 0; b <= nbands; ++b) count[b] = 0;
  for (uint32_t k = 0; k < added; ++k) {
    const int32_t b = rsa_cell(w.rsa_y[n0 + k], y0, inv_band, nbands);
    w.cell_disc[n0 + k] = static_cast<uint32_t>(b);
    ++count[b + 1];
  }
  for (int32_t b = 0; b < nbands; ++b) count[b + 1] += count[b];
  for (uint32_t k = 0; k < added; ++k) order[count[w.cell_disc[n0 + k]]++] = k;
  uint32_t lo = 0;
  for (int32_t b = 0; b < nbands; ++b) {
    const uint32_t hi = count[b];
    for (uint32_t a = lo + 1; a < hi; ++a) {
      const uint32_t key = order[a];
      const R kx = w.rsa_x[n0 + key];
      uint32_t q = a;
      while (q > lo && w.rsa_x[n0 + order[q - 1]] > kx) {
        order[q] = order[q - 1];
        --q;
      }
      order[q] = key;
    }
    lo = hi;
  }
  }

  // Commit (every scratch value is read before disc_init overwrites mass[]).
  R r_added = R(0);
  for (uint32_t k = 0; k < added; ++k) {
    const uint32_t src = n0 + order[k];
    w.body[n0 + k].x = w.rsa_x[src];
    w.body[n0 + k].y = w.rsa_y[src];
    w.body[n0 + k].r = w.mass[src];
    r_added = num_max(r_added, w.mass[src]);
  }
  for (uint32_t k = 0; k < added; ++k) {
    const uint32_t id = n0 + k;
    const R r = w.body[id].r;
    R m, inertia;
    rsa_disc_constants(sizes, r, &m, &inertia);
    disc_init(w, id, w.body[id].x, w.body[id].y, r, m, inertia);
  }
  w.rng = rng;
  if (added) w.r_bound = num_max(w.r_bound, r_added);
  w.n = n0 + added;
  w.list_valid = 0;
  w.ledger.started = 0;
  ++w.epoch;
  if (out_added) *out_added = added;
  return DEM_OK;
}

template void disc_init<double>(World<double>&, uint32_t, double, double, double, double, double);
template dem_status fill_rsa<double>(World<double>&, const RsaSizes<double>&, uint32_t, uint32_t, uint32_t*);
template void disc_init<Fixed>(World<Fixed>&, uint32_t, Fixed, Fixed, Fixed, Fixed, Fixed);
template dem_status fill_rsa<Fixed>(World<Fixed>&, const RsaSizes<Fixed>&, uint32_t, uint32_t, uint32_t*);

}  // namespace dem
