// neighbor.cpp - cell grid and near-pair list rebuild (see neighbor.h).
#include "neighbor.h"

// The half stencil's scan forced inline (out of line, its calls were half the rebuild's
// time at 1e3 discs), but not in a build for size: it grew the Cortex-M's -Os kernel by
// 2 KB.
#if defined(__OPTIMIZE_SIZE__)
#define DEM_SCAN_INLINE
#else
#define DEM_SCAN_INLINE __attribute__((always_inline))
#endif

namespace dem {

namespace {

// Grid geometry for one rebuild.
template <class R>
struct Grid {
  R x0, y0;          // origin
  R inv_cx, inv_cy;  // 1 / cell width, 1 / cell height
  int32_t ncx, ncy;
};

template <class R>
inline int32_t cell_index(R v, R origin, R inv, int32_t n) {
  const R t = (v - origin) * inv;
  // Written so that NaN lands in cell 0 instead of being converted (undefined).
  if (!(t >= R(0))) return 0;
  if (!(t < Num<R>::from_int(n))) return n - 1;
  return static_cast<int32_t>(Num<R>::to_int(t));
}

// Cell size from the cut-off, the caller's preference and the cell capacity.
template <class R>
bool make_grid(const World<R>& w, R cutoff, Grid<R>* g) {
  // 2^-20 relative margin: a disc misplaced by rounding at a cell border is still
  // within one cell of every disc closer than the cut-off.
  R c = num_max(cutoff, w.p.cell_size) * Num<R>::from_ratio(1048577, 1048576);
  const Body<R>* b = w.body;
  R xmin = b[0].x, xmax = b[0].x, ymin = b[0].y, ymax = b[0].y;
  for (uint32_t i = 1; i < w.n; ++i) {
    xmin = num_min(xmin, b[i].x);
    xmax = num_max(xmax, b[i].x);
    ymin = num_min(ymin, b[i].y);
    ymax = num_max(ymax, b[i].y);
  }
  const R lx = w.p.periodic_x ? w.p.period : xmax - xmin;
  const R ly = ymax - ymin;
  for (;;) {
    int64_t ncx, ncy;
    if (w.p.periodic_x) {
      const R q = lx / c;  // cells of width >= c that tile the period
      ncx = q < Num<R>::from_int(1) ? 1 : Num<R>::to_int(q);
    } else {
      const R q = lx / c;
      ncx = Num<R>::to_int(q) + 1;
    }
    ncy = Num<R>::to_int(ly / c) + 1;
    // Both below 2^30 before their product is taken (it then fits an int64).
    if (ncx < 0x40000000 && ncy < 0x40000000 && ncx * ncy <= static_cast<int64_t>(w.cap.cells)) {
      g->ncx = static_cast<int32_t>(ncx);
      g->ncy = static_cast<int32_t>(ncy);
      break;
    }
    c = c * Num<R>::from_ratio(3, 2);
  }
  g->y0 = ymin;
  g->inv_cy = Num<R>::from_int(1) / c;
  if (w.p.periodic_x) {
    g->x0 = w.walls[DEM_WALL_LEFT].pos;
    g->inv_cx = Num<R>::from_int(g->ncx) / lx;
  } else {
    g->x0 = xmin;
    g->inv_cx = Num<R>::from_int(1) / c;
  }
  return true;
}

// Sort out[lo, hi) by j (rows are short: insertion sort).
inline void sort_row(PairIJ* out, uint32_t lo, uint32_t hi) {
  for (uint32_t a = lo + 1; a < hi; ++a) {
    const PairIJ key = out[a];
    uint32_t b = a;
    while (b > lo && out[b - 1].j > key.j) {
      out[b] = out[b - 1];
      --b;
    }
    out[b] = key;
  }
}

// Carry the tangential history of the pairs of the current list into the new list
// (buffer nb, count pairs), both sorted by (i, j); new pairs start from zero.
template <class R>
void carry_history(World<R>& w, uint8_t nb, uint32_t count) {
  const PairIJ* out = w.pairs[nb];
  R* out_fs = w.pair_fs[nb];
  R* out_diss = w.pair_diss[nb];
  uint8_t* out_flags = w.pair_flags[nb];
  const PairIJ* old = w.pairs[w.cur];
  const R* old_fs = w.pair_fs[w.cur];
  const R* old_diss = w.pair_diss[w.cur];
  const uint8_t* old_flags = w.pair_flags[w.cur];
  const uint32_t old_n = w.np;
  uint32_t oc = 0;
  for (uint32_t a = 0; a < count; ++a) {
    const uint32_t i = out[a].i, j = out[a].j;
    while (oc < old_n && (old[oc].i < i || (old[oc].i == i && old[oc].j < j))) ++oc;
    const bool kept = oc < old_n && old[oc].i == i && old[oc].j == j;
    out_fs[a] = kept ? old_fs[oc] : R(0);
    out_diss[a] = kept ? old_diss[oc] : R(0);
    out_flags[a] = kept ? old_flags[oc] : uint8_t(0);  // a reader's rebuild keeps them
  }
}

// The near pairs of a grid whose neighbour cells are all distinct (any non-periodic
// grid; periodic ones at least 3 cells wide), each pair found once: disc a of cell
// (cx, cy) meets the discs after it in its own cell and those of the forward half of the
// stencil, (cx + 1, cy) and (cx - 1 .. cx + 1, cy + 1). The pairs (i < j) are collected
// unsorted in `tmp` (the new buffer's force column, free until the history is carried),
// then counting-sorted by i into `out` (the counts in cell_of, free once the cells are
// sorted) and each row by j: the same list as the full stencil's, with half the
// distance tests and none of its j > i tests. Returns false when w.cap.pairs is exceeded.
template <class R>
bool half_stencil_pairs(World<R>& w, const Grid<R>& g, R skin, R period, R half, PairIJ* out, R* tmp_storage,
                        uint32_t* out_count) {
  static_assert(sizeof(R) == sizeof(PairIJ), "a pair fits in a force slot");
  const uint32_t n = w.n;
  const bool per = w.p.periodic_x != 0;
  const uint32_t* start = w.cell_start;
  const uint32_t* cell_disc = w.cell_disc;
  const Body<R>* body = w.body;
  unsigned char* tmp = reinterpret_cast<unsigned char*>(tmp_storage);  // bytes may alias
  const int32_t ncx = g.ncx, ncy = g.ncy;
  uint32_t count = 0;
  for (int32_t cy = 0; cy < ncy; ++cy) {
    for (int32_t cx = 0; cx < ncx; ++cx) {
      const uint32_t c = static_cast<uint32_t>(cx) + static_cast<uint32_t>(cy) * static_cast<uint32_t>(ncx);
      // The forward cells as at most four ranges of the cell order.
      uint32_t r0[4], r1[4];
      int nr = 0;
      const bool right_in = cx + 1 < ncx;
      const uint32_t right = right_in ? c + 1 : c + 1 - static_cast<uint32_t>(ncx);  // wrapped when per
      const bool has_right = right_in || per;
      if (cy + 1 < ncy) {
        const uint32_t up = c + static_cast<uint32_t>(ncx);
        if (cx > 0 && right_in) {
          r0[nr] = start[up - 1];
          r1[nr++] = start[up + 2];
        } else {
          if (cx > 0) {
            r0[nr] = start[up - 1];
            r1[nr++] = start[up + 1];
          } else {
            if (per) {  // (ncx - 1, cy + 1)
              r0[nr] = start[up + static_cast<uint32_t>(ncx) - 1];
              r1[nr++] = start[up + static_cast<uint32_t>(ncx)];
            }
            r0[nr] = start[up];
            r1[nr++] = start[up + 1];
          }
          if (right_in) {
            r0[nr] = start[up + 1];
            r1[nr++] = start[up + 2];
          } else if (per) {  // (0, cy + 1)
            r0[nr] = start[up + 1 - static_cast<uint32_t>(ncx)];
            r1[nr++] = start[up + 2 - static_cast<uint32_t>(ncx)];
          }
        }
      }
      for (uint32_t s = start[c]; s < start[c + 1]; ++s) {
        const uint32_t a = cell_disc[s];
        const Body<R>& ba = body[a];
        auto near = [&](uint32_t b) DEM_SCAN_INLINE {
          const Body<R>& bb = body[b];
          R dx = bb.x - ba.x;
          if (per) dx = wrap_dx(dx, period, half);
          const R dy = bb.y - ba.y;
          const R cut = ba.r + bb.r + skin;
          return dx * dx + dy * dy < cut * cut;
        };
        auto scan = [&](uint32_t s0, uint32_t s1) DEM_SCAN_INLINE -> bool {
          if (s1 - s0 > w.cap.pairs - count) {  // the capacity checked pair by pair
            for (uint32_t t = s0; t < s1; ++t) {
              const uint32_t b = cell_disc[t];
              if (near(b)) {
                if (count >= w.cap.pairs) return false;
                const PairIJ pr{a < b ? a : b, a < b ? b : a};
                __builtin_memcpy(tmp + sizeof(PairIJ) * count++, &pr, sizeof pr);
              }
            }
            return true;
          }
          for (uint32_t t = s0; t < s1; ++t) {  // branch-free: every slot written
            const uint32_t b = cell_disc[t];
            const PairIJ pr{a < b ? a : b, a < b ? b : a};
            __builtin_memcpy(tmp + sizeof(PairIJ) * count, &pr, sizeof pr);
            count += static_cast<uint32_t>(near(b));
          }
          return true;
        };
        // Its own cell after it, and the right neighbour: one range unless wrapped.
        if (right_in) {
          if (!scan(s + 1, start[c + 2])) return false;
        } else {
          if (!scan(s + 1, start[c + 1])) return false;
          if (has_right && !scan(start[right], start[right + 1])) return false;
        }
        for (int k = 0; k < nr; ++k)
          if (!scan(r0[k], r1[k])) return false;
      }
    }
  }
  // Counting sort by i (stable), then each row by j.
  uint32_t* pos = w.cell_of;
  for (uint32_t i = 0; i < n; ++i) pos[i] = 0;
  for (uint32_t q = 0; q < count; ++q) {
    PairIJ pr;
    __builtin_memcpy(&pr, tmp + sizeof(PairIJ) * q, sizeof pr);
    ++pos[pr.i];
  }
  uint32_t acc = 0;
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t c = pos[i];
    pos[i] = acc;
    acc += c;
  }
  for (uint32_t q = 0; q < count; ++q) {
    PairIJ pr;
    __builtin_memcpy(&pr, tmp + sizeof(PairIJ) * q, sizeof pr);
    out[pos[pr.i]++] = pr;
  }
  // pos[i] is now the end of row i.
  for (uint32_t i = 0, lo = 0; i < n; lo = pos[i++]) sort_row(out, lo, pos[i]);
  *out_count = count;
  return true;
}

}  // namespace

template <class R>
R max_radius(const World<R>& w) {
  R rmax = R(0);
  for (uint32_t i = 0; i < w.n; ++i) rmax = num_max(rmax, w.body[i].r);
  return rmax;
}

template <class R>
dem_status rebuild_pairs(World<R>& w) {
  const uint32_t n = w.n;
  // Largest single move of the coming step: the skin must cover at least two of them.
  R max_step2 = R(0);
  for (uint32_t i = 0; i < n; ++i) {
    R mx, my;
    next_move(w, i, &mx, &my);
    max_step2 = num_max(max_step2, mx * mx + my * my);
  }
  const R skin = num_max(w.p.skin, Num<R>::from_int(4) * Num<R>::sqrt(max_step2));
  const R rmax = max_radius(w);
  const R cutoff = rmax + rmax + skin;
  const R period = w.p.period;
  const R half = period * Num<R>::from_ratio(1, 2);
  const bool per = w.p.periodic_x != 0;  // a local: the list's stores could alias the field
  if (per && !(cutoff + cutoff < period)) return DEM_ERR_GEOMETRY;

  const uint8_t nb = static_cast<uint8_t>(1 - w.cur);
  PairIJ* out = w.pairs[nb];
  uint32_t count = 0;

  if (n > 0) {
    Grid<R> g;
    make_grid(w, cutoff, &g);
    const uint32_t ncells = static_cast<uint32_t>(g.ncx) * static_cast<uint32_t>(g.ncy);
    // Counting sort of discs by cell; each cell's discs end up in increasing id order.
    uint32_t* start = w.cell_start;
    for (uint32_t c = 0; c <= ncells; ++c) start[c] = 0;
    for (uint32_t i = 0; i < n; ++i) {
      const int32_t cx = cell_index(w.body[i].x, g.x0, g.inv_cx, g.ncx);
      const int32_t cy = cell_index(w.body[i].y, g.y0, g.inv_cy, g.ncy);
      const uint32_t c = static_cast<uint32_t>(cx) + static_cast<uint32_t>(cy) * static_cast<uint32_t>(g.ncx);
      w.cell_of[i] = c;
      ++start[c + 1];
    }
    for (uint32_t c = 0; c < ncells; ++c) start[c + 1] += start[c];
    for (uint32_t i = 0; i < n; ++i) w.cell_disc[start[w.cell_of[i]]++] = i;
    for (uint32_t c = ncells; c > 0; --c) start[c] = start[c - 1];
    start[0] = 0;

    if (!per || g.ncx >= 3) {
      if (!half_stencil_pairs(w, g, skin, period, half, out, w.pair_fs[nb].ptr(), &count)) return DEM_ERR_CAPACITY;
    } else {
      // A periodic grid 1 or 2 cells wide: each disc scans its whole 3x3 stencil for
      // j > i, its row built in place. The x offsets are reduced where the wrapped ones
      // would visit a cell twice.
      int32_t xoff[3] = {-1, 0, 1};
      int nxoff = 3;
      if (w.p.periodic_x && g.ncx == 1) {
        xoff[0] = 0;
        nxoff = 1;
      } else if (w.p.periodic_x && g.ncx == 2) {
        xoff[0] = 0;
        xoff[1] = 1;
        nxoff = 2;
      }

      for (uint32_t i = 0; i < n; ++i) {
        const Body<R>& bi = w.body[i];
        const int32_t cx = static_cast<int32_t>(w.cell_of[i] % static_cast<uint32_t>(g.ncx));
        const int32_t cy = static_cast<int32_t>(w.cell_of[i] / static_cast<uint32_t>(g.ncx));
        const uint32_t row = count;
        // Candidates j > i among the discs of a range of the cell order, appended to the row.
        // Branch-free where the whole range fits (every candidate's slot is written, the
        // count advances only for a near pair: whether j > i and whether the pair is near
        // are coin flips a predictor gets wrong half the time); else with the capacity
        // checked pair by pair.
        auto scan = [&](uint32_t s0, uint32_t s1) -> bool {
          if (s1 - s0 <= w.cap.pairs - count) {
            for (uint32_t s = s0; s < s1; ++s) {
              const uint32_t j = w.cell_disc[s];
              const Body<R>& bj = w.body[j];
              R dx = bj.x - bi.x;
              if (per) dx = wrap_dx(dx, period, half);
              const R dy2 = bj.y - bi.y;
              const R cut = bi.r + bj.r + skin;
              out[count].i = i;
              out[count].j = j;
              count += static_cast<uint32_t>(j > i) & static_cast<uint32_t>(dx * dx + dy2 * dy2 < cut * cut);
            }
            return true;
          }
          for (uint32_t s = s0; s < s1; ++s) {
            const uint32_t j = w.cell_disc[s];
            if (j <= i) continue;
            const Body<R>& bj = w.body[j];
            R dx = bj.x - bi.x;
            if (per) dx = wrap_dx(dx, period, half);
            const R dy2 = bj.y - bi.y;
            const R cut = bi.r + bj.r + skin;
            if (dx * dx + dy2 * dy2 < cut * cut) {
              if (count >= w.cap.pairs) return false;
              out[count].i = i;
              out[count].j = j;
              ++count;
            }
          }
          return true;
        };
        for (int32_t dy = -1; dy <= 1; ++dy) {
          const int32_t yy = cy + dy;
          if (yy < 0 || yy >= g.ncy) continue;
          const uint32_t rc = static_cast<uint32_t>(yy) * static_cast<uint32_t>(g.ncx);
          if (nxoff == 3 && cx > 0 && cx + 1 < g.ncx) {
            // Cells cx - 1, cx, cx + 1 of a grid row are consecutive in the cell order: their
            // discs are one range (the set of candidates is the same; the row is sorted).
            const uint32_t c = rc + static_cast<uint32_t>(cx);
            if (!scan(start[c - 1], start[c + 2])) return DEM_ERR_CAPACITY;
            continue;
          }
          for (int k = 0; k < nxoff; ++k) {
            int32_t xx = cx + xoff[k];
            if (per) {
              if (xx < 0) xx += g.ncx;
              if (xx >= g.ncx) xx -= g.ncx;
            } else if (xx < 0 || xx >= g.ncx) {
              continue;
            }
            const uint32_t c = static_cast<uint32_t>(xx) + rc;
            if (!scan(start[c], start[c + 1])) return DEM_ERR_CAPACITY;
          }
        }
        sort_row(out, row, count);  // the discs of nine cells
      }
    }
    carry_history(w, nb, count);
  }

  // Discs that may touch a wall before the next rebuild: a disc moves less than half the
  // skin and a wall less than a quarter of it (world_step rebuilds otherwise), so a gap
  // of at least 0.75 skin cannot close. Listed with a margin: gap < skin.
  uint32_t nw = 0;
  for (uint32_t i = 0; i < n; ++i) {
    const Body<R>& b = w.body[i];
    R gap = (w.walls[DEM_WALL_TOP].pos - b.y) - b.r;
    gap = num_min(gap, (b.y - w.walls[DEM_WALL_BOTTOM].pos) - b.r);
    if (!w.p.periodic_x) {
      gap = num_min(gap, (b.x - w.walls[DEM_WALL_LEFT].pos) - b.r);
      gap = num_min(gap, (w.walls[DEM_WALL_RIGHT].pos - b.x) - b.r);
    }
    if (!(gap >= skin)) w.near_wall[nw++] = i;  // NaN-safe: listed
  }
  w.n_near_wall = nw;
  for (int k = 0; k < kWalls; ++k) w.wall_at_build[k] = w.walls[k].pos;

  // Success: swap the new list in and restart the displacement bookkeeping.
  w.cur = nb;
  w.np = count;
  w.skin_used = skin;
  w.rebuild_limit = skin * Num<R>::from_ratio(999, 2000);
  w.travel = R(0);
  w.next_move = Num<R>::sqrt(max_step2);
  w.list_valid = 1;
  return DEM_OK;
}

template dem_status rebuild_pairs<double>(World<double>&);
template double max_radius<double>(const World<double>&);
template dem_status rebuild_pairs<Fixed>(World<Fixed>&);
template Fixed max_radius<Fixed>(const World<Fixed>&);

}  // namespace dem
