// measure.cpp - energies, stresses and contact geometry for readers (see measure.h).
#include "measure.h"

#include "contact_law.h"
#include "neighbor.h"

namespace dem {

namespace {

template <class R>
inline R normal_force_of(const World<R>& w, const Material<R>& m, R h) {
  return w.p.normal_law == DEM_NORMAL_HERTZ ? normal_force<R, DEM_NORMAL_HERTZ>(m.cn, h)
                                            : normal_force<R, DEM_NORMAL_LINEAR>(m.cn, h);
}

template <class R>
inline R lever_of(const World<R>& w, R r, R h) {
  const R half = Num<R>::from_ratio(1, 2);
  return w.p.lever == DEM_LEVER_CONTACT ? lever_arm<R, DEM_LEVER_CONTACT>(r, h, half)
                                        : lever_arm<R, DEM_LEVER_RADIUS>(r, h, half);
}

// The 2x2 tensor sum F (x) (a n) for a force F = -fn n + fs t on a disc, t = (-ny, nx).
template <class R>
inline void add_moment(R* s, const ContactGeom<R>& g) {
  const R fx = -(g.fn * g.nx) - g.fs * g.ny;
  const R fy = g.fs * g.nx - g.fn * g.ny;
  const R rx = g.a * g.nx, ry = g.a * g.ny;
  s[0] = s[0] + fx * rx;
  s[1] = s[1] + fx * ry;
  s[2] = s[2] + fy * rx;
  s[3] = s[3] + fy * ry;
}

}  // namespace

template <class R>
bool pair_contact(const World<R>& w, uint32_t k, ContactGeom<R>* g, R* aj) {
  const PairIJ pr = w.pairs[w.cur][k];
  const Body<R>& a = w.body[pr.i];
  const Body<R>& b = w.body[pr.j];
  R dx = b.x - a.x;
  if (w.p.periodic_x) dx = wrap_dx(dx, w.p.period, w.p.period * Num<R>::from_ratio(1, 2));
  const R dy = b.y - a.y;
  const R d2 = dx * dx + dy * dy, rs = a.r + b.r;
  if (!(d2 < rs * rs)) return false;
  pair_normal(dx, dy, d2, rs, Num<R>::from_int(1), &g->nx, &g->ny, &g->h);  // as in the force pass
  g->a = lever_of(w, a.r, g->h);
  *aj = lever_of(w, b.r, g->h);
  g->fn = normal_force_of(w, w.p.disc, g->h);
  g->fs = w.pair_fs[w.cur][k];
  return true;
}

template <class R>
bool wall_contact_geom(const World<R>& w, uint32_t i, int k, ContactGeom<R>* g) {
  if (w.p.periodic_x && (k == DEM_WALL_LEFT || k == DEM_WALL_RIGHT)) return false;
  if (w.glued[i]) return false;  // part of its belt: its wall contacts are frozen, not forces
  const Body<R>& b = w.body[i];
  const R one = Num<R>::from_int(1);
  g->nx = R(0);
  g->ny = R(0);
  switch (k) {
    case DEM_WALL_LEFT: g->nx = -one; break;
    case DEM_WALL_RIGHT: g->nx = one; break;
    case DEM_WALL_BOTTOM: g->ny = -one; break;
    default: g->ny = one; break;
  }
  g->h = wall_overlap(b, k, w.walls[k].pos);
  if (!(g->h > R(0))) return false;
  g->a = lever_of(w, b.r, g->h);
  g->fn = normal_force_of(w, w.p.wall, g->h);
  g->fs = w.wall_fs[i][k];
  return true;
}

template <class R>
R kinetic_energy(const World<R>& w) {
  const R half = Num<R>::from_ratio(1, 2);
  R ke = R(0);
  for (uint32_t i = 0; i < w.n; ++i) {
    if (w.glued[i]) continue;  // glued discs are part of their belt
    const Body<R>& b = w.body[i];
    ke = ke + half * w.mass[i] * (b.vx * b.vx + b.vy * b.vy) + half * w.inertia[i] * (b.omega * b.omega);
  }
  return ke;
}

template <class R>
R elastic_energy(const World<R>& w) {
  R e = R(0);
  ContactGeom<R> g;
  R aj;
  for (uint32_t k = 0; k < w.np; ++k)
    if (pair_contact(w, k, &g, &aj)) e = e + contact_energy(w.p.normal_law, w.p.disc.cn, w.p.disc.cs, g.h, g.fs);
  for (uint32_t i = 0; i < w.n; ++i) {
    for (int k = 0; k < kWalls; ++k)
      if (wall_contact_geom(w, i, k, &g)) e = e + contact_energy(w.p.normal_law, w.p.wall.cn, w.p.wall.cs, g.h, g.fs);
  }
  return e;
}

template <class R>
void ledger_start(World<R>& w) {
  Ledger<R>& L = w.ledger;
  L.started = 1;
  L.start_step = w.step;
  L.e_initial = kinetic_energy(w) + elastic_energy(w);
  using Acc = typename Num<R>::Acc;
  L.w_walls = L.d_dd = L.d_dw = L.d_visc = Acc(0);
  L.step_w_walls = L.step_d_dd = L.step_d_dw = L.step_d_visc = R(0);
}

template <class R>
void disc_stresses(const World<R>& w, dem_stress* out) {
  // Accumulate sum F (x) (x^c - x) per disc in out[i].s11..s22 (as doubles of R sums:
  // R is double here; a fixed-point R converts at the end of each disc).
  for (uint32_t i = 0; i < w.n; ++i) out[i].s11 = out[i].s12 = out[i].s21 = out[i].s22 = 0.0;
  ContactGeom<R> g;
  R aj;
  for (uint32_t k = 0; k < w.np; ++k) {
    if (!pair_contact(w, k, &g, &aj)) continue;
    const PairIJ pr = w.pairs[w.cur][k];
    R si[4] = {R(0), R(0), R(0), R(0)};
    add_moment(si, g);  // on i at a_i n
    R sj[4] = {R(0), R(0), R(0), R(0)};
    ContactGeom<R> gj = g;  // on j: force -F at -a_j n, i.e. the same product with a_j
    gj.a = aj;
    add_moment(sj, gj);
    dem_stress& a = out[pr.i];
    dem_stress& b = out[pr.j];
    a.s11 += Num<R>::to_double(si[0]);
    a.s12 += Num<R>::to_double(si[1]);
    a.s21 += Num<R>::to_double(si[2]);
    a.s22 += Num<R>::to_double(si[3]);
    b.s11 += Num<R>::to_double(sj[0]);
    b.s12 += Num<R>::to_double(sj[1]);
    b.s21 += Num<R>::to_double(sj[2]);
    b.s22 += Num<R>::to_double(sj[3]);
  }
  const double pi = 3.14159265358979323846;
  for (uint32_t i = 0; i < w.n; ++i) {
    dem_stress& s = out[i];
    for (int k = 0; k < kWalls; ++k) {
      if (!wall_contact_geom(w, i, k, &g)) continue;
      R sw[4] = {R(0), R(0), R(0), R(0)};
      add_moment(sw, g);
      s.s11 += Num<R>::to_double(sw[0]);
      s.s12 += Num<R>::to_double(sw[1]);
      s.s21 += Num<R>::to_double(sw[2]);
      s.s22 += Num<R>::to_double(sw[3]);
    }
    // Inertial term M = (I/2) [[-omega^2, -alpha], [alpha, -omega^2]], subtracted.
    const double r = Num<R>::to_double(w.body[i].r), om = Num<R>::to_double(w.body[i].omega);
    const double al = Num<R>::to_double(w.acc[i].z), hI = 0.5 * Num<R>::to_double(w.inertia[i]);
    const double inv_v = 1.0 / (pi * r * r);
    s.s11 = (s.s11 + hI * om * om) * inv_v;
    s.s12 = (s.s12 + hI * al) * inv_v;
    s.s21 = (s.s21 - hI * al) * inv_v;
    s.s22 = (s.s22 + hI * om * om) * inv_v;
    // Principal values of the symmetric part and the direction of the smaller one.
    const double a = s.s11, c = s.s22, b = 0.5 * (s.s12 + s.s21);
    const double mean = 0.5 * (a + c), dev = 0.5 * (a - c);
    const double rad = Num<double>::sqrt(dev * dev + b * b);
    s.p1 = mean + rad;
    s.p2 = mean - rad;
    // Eigenvector of p2 from whichever row of (A - p2 I) is better conditioned.
    double ex = b, ey = s.p2 - a;
    const double fx = s.p2 - c, fy = b;
    if (fx * fx + fy * fy > ex * ex + ey * ey) {
      ex = fx;
      ey = fy;
    }
    const double norm2 = ex * ex + ey * ey;
    if (!(norm2 > 0.0)) {  // isotropic: every direction is principal
      ex = 1.0;
      ey = 0.0;
    } else {
      const double inv = 1.0 / Num<double>::sqrt(norm2);
      ex *= inv;
      ey *= inv;
    }
    if (ey < 0.0 || (ey == 0.0 && ex < 0.0)) {
      ex = -ex;
      ey = -ey;
    }
    s.dir_x = ex + 0.0;  // + 0.0 turns -0 into +0
    s.dir_y = ey + 0.0;
  }
}

template <class R>
void box_stress(const World<R>& w, double out[4]) {
  // Summed in double: a sum over every wall contact outgrows a fixed-point R at large
  // N (6e9 at 1e5 discs); for R = double this is the same sum in the same order.
  double s[4] = {0.0, 0.0, 0.0, 0.0};
  ContactGeom<R> g;
  for (uint32_t i = 0; i < w.n; ++i) {
    const Body<R>& b = w.body[i];
    for (int k = 0; k < kWalls; ++k) {
      if (!wall_contact_geom(w, i, k, &g)) continue;
      const R fx = -(g.fn * g.nx) - g.fs * g.ny;
      const R fy = g.fs * g.nx - g.fn * g.ny;
      const R cx = b.x + g.a * g.nx, cy = b.y + g.a * g.ny;
      s[0] = s[0] + Num<R>::to_double(fx * cx);
      s[1] = s[1] + Num<R>::to_double(fx * cy);
      s[2] = s[2] + Num<R>::to_double(fy * cx);
      s[3] = s[3] + Num<R>::to_double(fy * cy);
    }
  }
  // Glued discs are part of the belts: their contacts with free discs are contacts of
  // the boundary (the force of the glued disc on the free one, at the free one's contact
  // point).
  if ((w.drive.n_glued[0] | w.drive.n_glued[1]) != 0) {
    R aj;
    for (uint32_t k = 0; k < w.np; ++k) {
      const PairIJ pr = w.pairs[w.cur][k];
      if ((w.glued[pr.i] != 0) == (w.glued[pr.j] != 0)) continue;
      if (!pair_contact(w, k, &g, &aj)) continue;
      // Force on i: -fn n + fs t.
      R fx = -(g.fn * g.nx) - g.fs * g.ny, fy = g.fs * g.nx - g.fn * g.ny;
      R cx, cy;
      if (w.glued[pr.j]) {  // i free, pushed by j
        cx = w.body[pr.i].x + g.a * g.nx;
        cy = w.body[pr.i].y + g.a * g.ny;
      } else {              // j free, pushed by i with the opposite force
        fx = -fx;
        fy = -fy;
        cx = w.body[pr.j].x - aj * g.nx;
        cy = w.body[pr.j].y - aj * g.ny;
      }
      s[0] = s[0] + Num<R>::to_double(fx * cx);
      s[1] = s[1] + Num<R>::to_double(fx * cy);
      s[2] = s[2] + Num<R>::to_double(fy * cx);
      s[3] = s[3] + Num<R>::to_double(fy * cy);
    }
  }
  const R width = w.p.periodic_x ? w.p.period : w.walls[DEM_WALL_RIGHT].pos - w.walls[DEM_WALL_LEFT].pos;
  const double area = Num<R>::to_double(width * (w.walls[DEM_WALL_TOP].pos - w.walls[DEM_WALL_BOTTOM].pos));
  for (int k = 0; k < 4; ++k) out[k] = s[k] / area;
}

template bool pair_contact<double>(const World<double>&, uint32_t, ContactGeom<double>*, double*);
template bool wall_contact_geom<double>(const World<double>&, uint32_t, int, ContactGeom<double>*);
template double kinetic_energy<double>(const World<double>&);
template double elastic_energy<double>(const World<double>&);
template void ledger_start<double>(World<double>&);
template void disc_stresses<double>(const World<double>&, dem_stress*);
template void box_stress<double>(const World<double>&, double*);

template bool pair_contact<Fixed>(const World<Fixed>&, uint32_t, ContactGeom<Fixed>*, Fixed*);
template bool wall_contact_geom<Fixed>(const World<Fixed>&, uint32_t, int, ContactGeom<Fixed>*);
template Fixed kinetic_energy<Fixed>(const World<Fixed>&);
template Fixed elastic_energy<Fixed>(const World<Fixed>&);
template void ledger_start<Fixed>(World<Fixed>&);
template void disc_stresses<Fixed>(const World<Fixed>&, dem_stress*);
template void box_stress<Fixed>(const World<Fixed>&, double*);

}  // namespace dem
