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

template <class R>
struct Bounds {  // of the discs' centres
  R xmin, xmax, ymin, ymax;
};

template <class R>
Bounds<R> bounds_of(const World<R>& w) {  // w.n > 0
  const Body<R>* b = w.body;
  Bounds<R> o{b[0].x, b[0].x, b[0].y, b[0].y};
  for (uint32_t i = 1; i < w.n; ++i) {
    o.xmin = num_min(o.xmin, b[i].x);
    o.xmax = num_max(o.xmax, b[i].x);
    o.ymin = num_min(o.ymin, b[i].y);
    o.ymax = num_max(o.ymax, b[i].y);
  }
  return o;
}

// Cell size from the cut-off, the caller's preference and the room for cells (at most
// the cell capacity).
template <class R>
bool make_grid(const World<R>& w, const Bounds<R>& bb, R cutoff, Grid<R>* g, uint64_t room) {
  // 2^-20 relative margin: a disc misplaced by rounding at a cell border is still
  // within one cell of every disc closer than the cut-off.
  R c = num_max(cutoff, w.p.cell_size) * Num<R>::from_ratio(1048577, 1048576);
  const R xmin = bb.xmin, xmax = bb.xmax, ymin = bb.ymin;
  const R lx = w.p.periodic_x ? w.p.period : xmax - xmin;
  const R ly = bb.ymax - ymin;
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
    if (ncx < 0x40000000 && ncy < 0x40000000 && ncx * ncy <= static_cast<int64_t>(room)) {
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

// A cell and its forward neighbours: each neighbouring pair of cells met once.
constexpr int8_t kForward[5][2] = {{0, 0}, {1, 0}, {-1, 1}, {0, 1}, {1, 1}};

// The walls' positions, as locals (stores of reals could alias the world's fields).
template <class R>
struct WallPos {
  R top, bottom, left, right;
};
template <class R>
inline WallPos<R> wall_pos(const World<R>& w) {
  return {w.walls[DEM_WALL_TOP].pos, w.walls[DEM_WALL_BOTTOM].pos, w.walls[DEM_WALL_LEFT].pos,
          w.walls[DEM_WALL_RIGHT].pos};
}

// Disc b's least gap to the walls that bound it (top and bottom; left and right unless x
// is periodic): what the near-wall list is made of, and what list_recheck measures of the
// discs outside it. A NaN stays NaN (the rebuild lists such a disc).
template <class R>
inline R wall_gap(const Body<R>& b, const WallPos<R>& wp, bool per) {
  R gap = (wp.top - b.y) - b.r;
  gap = num_min(gap, (b.y - wp.bottom) - b.r);
  if (!per) {
    gap = num_min(gap, (b.x - wp.left) - b.r);
    gap = num_min(gap, (wp.right - b.x) - b.r);
  }
  return gap;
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

  Bounds<R> bb{R(0), R(0), R(0), R(0)};
  if (n > 0) {
    bb = bounds_of(w);
    Grid<R> g;
    make_grid(w, bb, cutoff, &g, w.cap.cells);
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

  // What list_recheck measures from: a grid at least two cut-offs wide (its boxes go in
  // the inactive buffer's force and work columns, two values per cell each), and for each
  // disc the position the list was built from (dem_fill_rsa's scratch holds centres beyond
  // n only, and any disc it adds invalidates the list) and its cell, with bit 31 set for
  // the discs of the near-wall list (cell_of is the rebuild's scratch, free from here on).
  // A list built while the first rechecks are skipped (list_recheck) is never rechecked:
  // its first recheck rebuilds at once, so none of this is made for it.
  Grid<R> cg;
  cg.ncx = cg.ncy = 0;  // no grid: list_recheck rebuilds
  const bool checked = w.recheck_skip == 0;
  const uint64_t room = w.cap.cells < w.cap.pairs / 2 ? w.cap.cells : w.cap.pairs / 2;
  if (checked && n > 0 && room > 0) make_grid(w, bb, cutoff + cutoff, &cg, room);
  w.check_ncx = static_cast<uint32_t>(cg.ncx);
  w.check_ncy = static_cast<uint32_t>(cg.ncy);
  w.check_far = cutoff + cutoff - rmax - rmax;  // cells two apart: this gap at least
  w.recheck_kept = 0;

  // Discs that may touch a wall before the next rebuild: a disc moves less than half the
  // skin and a wall less than a quarter of it (world_step rebuilds otherwise, or
  // list_recheck has measured that it cannot), so a gap of at least 0.75 skin cannot
  // close. Listed with a margin: gap < skin.
  const WallPos<R> wp = wall_pos(w);
  uint32_t nw = 0;
  for (uint32_t i = 0; i < n; ++i) {
    const Body<R>& b = w.body[i];
    const bool near = !(wall_gap(b, wp, per) >= skin);  // NaN-safe: listed
    if (near) w.near_wall[nw++] = i;
    if (!cg.ncx) continue;
    w.rsa_x[i] = b.x;
    w.rsa_y[i] = b.y;
    const int32_t cx = cell_index(b.x, cg.x0, cg.inv_cx, cg.ncx);
    const int32_t cy = cell_index(b.y, cg.y0, cg.inv_cy, cg.ncy);
    w.cell_of[i] = (near ? 0x80000000u : 0u) |
                   (static_cast<uint32_t>(cx) + static_cast<uint32_t>(cy) * static_cast<uint32_t>(cg.ncx));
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

// Why a recheck: the travel bound sums each step's largest move, so every step is charged
// the fastest disc's move, whichever disc it is and whichever way it goes, and both discs
// of a pair are charged it. A packing's discs vibrate and turn back, and sheared discs
// move together with their neighbours, so the bound outgrows what the list needs: that no
// pair left out of it (farther apart than r_i + r_j + skin at the rebuild) has closed its
// gap, and no disc left out of the near-wall list has reached a wall.
//
// What it measures, from the positions of the last rebuild (rsa_x, rsa_y) to now, in one
// sweep over the discs and one over the cells of a grid at least two cut-offs wide
// (binned by the rebuild's positions, cell_of):
// - per cell, the box of its discs' displacements. Two discs of one cell or of two
//   neighbouring cells have closed their gap by at most the diagonal of the two boxes'
//   union, dpair;
// - the largest displacement, dmax: two discs of cells two or more apart started more
//   than two cut-offs apart, so they touch only after closing check_far, more than
//   2 dmax;
// - the smallest gap to a wall now of the discs not in the near-wall list, gmin (a wall
//   may still move up to half the skin from where it is: walls_moved bounds its move
//   from the rebuild by a quarter).
// From then on every disc moves at most the travel summed since, so the list stays
// complete while that travel is below the headroom left by all three; the new travel
// bound is the rebuild limit less that headroom. When the headroom, less the coming move,
// is an eighth of the limit or less, the list is rebuilt instead (rechecks would come
// every few steps). Rounding: the sums, products and the square root are rounded by far
// less than the margins (the limit is 0.4995 skin, the cells 2^-20 wider). Returns 0 (rebuild),
// 1 (kept) or 2 (kept with more than a quarter of the limit to spare: worth its sweep).
namespace {

template <class R>
int recheck_measure(World<R>& w) {
  const uint32_t n = w.n;
  const uint32_t ncx = w.check_ncx, ncy = w.check_ncy;
  if (n == 0 || ncx == 0) return 0;
  const R period = w.p.period;
  const R phalf = period * Num<R>::from_ratio(1, 2);
  const bool per = w.p.periodic_x != 0;
  const uint32_t ncells = ncx * ncy;
  const uint8_t nb = static_cast<uint8_t>(1 - w.cur);
  R* bx = w.pair_fs[nb];    // cell k: lowest and highest x displacement at 2k, 2k + 1
  R* by = w.pair_diss[nb];  // the same for y
  const R big = Num<R>::from_int(0x40000000);  // empty: lowest > highest
  for (uint32_t k = 0; k < ncells; ++k) {
    bx[2 * k] = by[2 * k] = big;
    bx[2 * k + 1] = by[2 * k + 1] = -big;
  }

  R dmax2 = R(0);
  R gmin = big;  // no disc outside the near-wall list: no limit
  const WallPos<R> wp = wall_pos(w);
  // Locals: the boxes' stores could alias the world's fields, which GCC then reloads.
  const Body<R>* body = w.body;
  const R* rx = w.rsa_x;
  const R* ry = w.rsa_y;
  const uint32_t* cell = w.cell_of;
  for (uint32_t i = 0; i < n; ++i) {
    const Body<R>& b = body[i];
    R dx = b.x - rx[i];
    if (per) dx = wrap_dx(dx, period, phalf);  // a disc wrapped by the period
    const R dy = b.y - ry[i];
    const R d2 = dx * dx + dy * dy;
    if (!(d2 <= dmax2)) {
      if (!(d2 > dmax2)) return 0;  // NaN (or Fixed's poison): rebuild, which reports it
      dmax2 = d2;
    }
    const uint32_t code = cell[i];
    const uint32_t k = code & 0x7fffffffu;
    bx[2 * k] = num_min(bx[2 * k], dx);
    bx[2 * k + 1] = num_max(bx[2 * k + 1], dx);
    by[2 * k] = num_min(by[2 * k], dy);
    by[2 * k + 1] = num_max(by[2 * k + 1], dy);
    if (code >> 31) continue;  // in the near-wall list
    gmin = num_min(gmin, wall_gap(b, wp, per));
  }

  // The largest diagonal of a cell's box joined with its own and its forward neighbours'.
  R dpair2 = R(0);
  for (uint32_t cy = 0; cy < ncy; ++cy) {
    for (uint32_t cx = 0; cx < ncx; ++cx) {
      const uint32_t k = cx + cy * ncx;
      if (bx[2 * k] > bx[2 * k + 1]) continue;  // empty
      for (int o = 0; o < 5; ++o) {
        int64_t xx = int64_t(cx) + kForward[o][0];
        const uint32_t yy = cy + static_cast<uint32_t>(kForward[o][1]);
        if (yy >= ncy) continue;
        if (per) {
          if (xx < 0) xx += ncx;
          if (xx >= int64_t(ncx)) xx -= ncx;
        } else if (xx < 0 || xx >= int64_t(ncx)) {
          continue;
        }
        const uint32_t m = static_cast<uint32_t>(xx) + yy * ncx;
        const R ux = num_max(bx[2 * k + 1], bx[2 * m + 1]) - num_min(bx[2 * k], bx[2 * m]);
        const R uy = num_max(by[2 * k + 1], by[2 * m + 1]) - num_min(by[2 * k], by[2 * m]);
        dpair2 = num_max(dpair2, ux * ux + uy * uy);  // an empty m leaves k's own box
      }
    }
  }

  // Headrooms for the travel from now on (each disc moves at most that much).
  const R limit = w.rebuild_limit;  // 0.4995 skin
  const R half_skin = w.skin_used * Num<R>::from_ratio(1, 2);
  R head = limit - Num<R>::sqrt(dpair2) * Num<R>::from_ratio(1, 2);  // two discs: twice the travel
  head = num_min(head, w.check_far * Num<R>::from_ratio(999, 2000) - Num<R>::sqrt(dmax2));
  head = num_min(head, gmin - half_skin * Num<R>::from_ratio(1001, 1000));
  const R room = head - w.next_move;
  if (!(room > limit * Num<R>::from_ratio(1, 8))) return 0;
  w.travel = limit - head;
  return room > limit * Num<R>::from_ratio(1, 4) ? 2 : 1;
}

}  // namespace

// A recheck's sweep costs an eighth to a tenth of a rebuild (docs/performance.md,
// 2026-12-25, third session). When the first recheck of a list fails or keeps it with a
// quarter of the limit or less to spare, the discs close their gaps about as fast as the
// travel bound grows (discs sliding past each other at a belt) and the recheck barely
// pays: the first rechecks of the next 1, 3, 7, .. 63 lists are skipped (rebuilt at once,
// and built without the recheck's data: rebuild_pairs) until one pays again. Later
// rechecks of a list that was kept end it when they fail: that is their normal end.
template <class R>
bool list_recheck(World<R>& w) {
  const bool first = !w.recheck_kept;
  if (first && w.recheck_skip) {
    --w.recheck_skip;
    return false;
  }
  ++w.n_rechecks;
  const int kept = recheck_measure(w);
  if (kept) w.recheck_kept = 1;
  if (first && kept == 2) {
    w.recheck_backoff = 0;
  } else if (first) {
    if (w.recheck_backoff < 6) ++w.recheck_backoff;
    w.recheck_skip = static_cast<uint8_t>((1u << w.recheck_backoff) - 1u);
  }
  return kept != 0;
}

template dem_status rebuild_pairs<double>(World<double>&);
template bool list_recheck<double>(World<double>&);
template bool list_recheck<Fixed>(World<Fixed>&);
template double max_radius<double>(const World<double>&);
template dem_status rebuild_pairs<Fixed>(World<Fixed>&);
template Fixed max_radius<Fixed>(const World<Fixed>&);

}  // namespace dem
