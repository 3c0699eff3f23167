// frames_out.cpp - ParaView series and LAMMPS dumps (frames_out.h).
#include "frames_out.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include <dirent.h>
#include <sys/stat.h>

#include "errors.h"
#include "files.h"
#include "kernel_check.h"
#include "numfmt.h"

namespace demsim {
namespace {

void num(std::string& out, double v) {
  append_double(out, v);
  out += ' ';
}

std::string step_name(const char* prefix, uint64_t step) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_%010llu.vtp", prefix, static_cast<unsigned long long>(step));
  return buf;
}

// One DataArray of n components from values (ascii).
void data_array(std::string& out, const char* type, const char* name, int comps, const std::string& values) {
  out += "        <DataArray type=\"";
  out += type;
  out += "\" Name=\"";
  out += name;
  out += "\" NumberOfComponents=\"" + std::to_string(comps) + "\" format=\"ascii\">\n          ";
  out += values;
  out += "\n        </DataArray>\n";
}

std::string polydata(size_t n_points, const std::string& points, const char* cell_kind, size_t n_cells,
                     const std::string& connectivity, const std::string& offsets, const std::string& point_data,
                     const std::string& cell_data) {
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      "  <PolyData>\n";
  const bool verts = std::strcmp(cell_kind, "Verts") == 0;
  out += "    <Piece NumberOfPoints=\"" + std::to_string(n_points) + "\" NumberOfVerts=\"" +
         std::to_string(verts ? n_cells : 0) + "\" NumberOfLines=\"" + std::to_string(verts ? 0 : n_cells) +
         "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  out += "      <PointData>\n" + point_data + "      </PointData>\n";
  out += "      <CellData>\n" + cell_data + "      </CellData>\n";
  out += "      <Points>\n";
  data_array(out, "Float64", "Points", 3, points);
  out += "      </Points>\n";
  out += std::string("      <") + cell_kind + ">\n";
  data_array(out, "Int64", "connectivity", 1, connectivity);
  data_array(out, "Int64", "offsets", 1, offsets);
  out += std::string("      </") + cell_kind + ">\n";
  out += "    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return out;
}

std::string dir_problem(const std::string& dir) {
  struct stat st;
  if (stat(dir.c_str(), &st) == 0) return S_ISDIR(st.st_mode) ? "" : "exists and is not a directory";
  if (mkdir(dir.c_str(), 0777) != 0) return std::string("cannot create the directory: ") + std::strerror(errno);
  return "";
}

}  // namespace

void append_dump_frame(std::string& out, const dem_world* w, std::vector<dem_stress>& scratch) {
  (void)scratch;
  dem_stats s;
  check(dem_get_stats(w, &s), "dem_get_stats", 0);
  dem_wall_state wall[DEM_WALL_COUNT];
  for (int k = 0; k < DEM_WALL_COUNT; ++k) check(dem_get_wall(w, static_cast<dem_wall>(k), &wall[k]), "dem_get_wall", s.step);
  dem_params p;
  check(dem_world_get_params(w, &p), "dem_world_get_params", s.step);
  const uint32_t n = dem_disc_count(w);
  out += "ITEM: TIMESTEP\n";
  append_u64(out, s.step);
  out += "\nITEM: NUMBER OF ATOMS\n";
  append_u64(out, n);
  out += p.periodic_x ? "\nITEM: BOX BOUNDS pp ff pp\n" : "\nITEM: BOX BOUNDS ff ff pp\n";
  const double x0 = p.periodic_x ? p.box_left : wall[DEM_WALL_LEFT].position;
  const double x1 = p.periodic_x ? p.box_right : wall[DEM_WALL_RIGHT].position;
  append_double(out, x0);
  out += ' ';
  append_double(out, x1);
  out += '\n';
  append_double(out, wall[DEM_WALL_BOTTOM].position);
  out += ' ';
  append_double(out, wall[DEM_WALL_TOP].position);
  out += "\n-0.5 0.5\nITEM: ATOMS id type x y z radius mass vx vy vz omegaz theta\n";
  for (uint32_t i = 0; i < n; ++i) {
    dem_disc_state d;
    check(dem_get_disc(w, i, &d), "dem_get_disc", s.step);
    append_u64(out, uint64_t{i} + 1);  // LAMMPS ids start at 1
    out += " 1 ";
    num(out, d.x);
    num(out, d.y);
    out += "0 ";
    num(out, d.r);
    num(out, d.m);
    num(out, d.vx);
    num(out, d.vy);
    out += "0 ";
    num(out, d.omega);
    append_double(out, d.theta);
    out += '\n';
  }
}

std::string vtp_discs(const dem_world* w, std::vector<dem_stress>& scratch) {
  const uint32_t n = dem_disc_count(w);
  if (scratch.size() < n) scratch.resize(n);
  const uint64_t step = dem_world_step(w);
  if (n) check(dem_get_stresses(w, scratch.data(), n), "dem_get_stresses", step);
  std::string pts, conn, offs, id, radius, mass, vel, omega, theta, stress, compression;
  for (uint32_t i = 0; i < n; ++i) {
    dem_disc_state d;
    check(dem_get_disc(w, i, &d), "dem_get_disc", step);
    const dem_stress& st = scratch[i];
    num(pts, d.x);
    num(pts, d.y);
    pts += "0 ";
    append_u64(conn, i);
    conn += ' ';
    append_u64(offs, uint64_t{i} + 1);
    offs += ' ';
    append_u64(id, i);
    id += ' ';
    num(radius, d.r);
    num(mass, d.m);
    num(vel, d.vx);
    num(vel, d.vy);
    vel += "0 ";
    num(omega, d.omega);
    num(theta, d.theta);
    // The 2D tensor in a 3 x 3 one (row-major), and the principal compression: the
    // direction of p2 times its magnitude when it compresses (p2 < 0), else 0.
    num(stress, st.s11);
    num(stress, st.s12);
    stress += "0 ";
    num(stress, st.s21);
    num(stress, st.s22);
    stress += "0 0 0 0 ";
    const double c = st.p2 < 0.0 ? -st.p2 : 0.0;
    num(compression, st.dir_x * c);
    num(compression, st.dir_y * c);
    compression += "0 ";
  }
  std::string pd;
  data_array(pd, "Int64", "id", 1, id);
  data_array(pd, "Float64", "radius", 1, radius);
  data_array(pd, "Float64", "mass", 1, mass);
  data_array(pd, "Float64", "velocity", 3, vel);
  data_array(pd, "Float64", "omega", 1, omega);
  data_array(pd, "Float64", "theta", 1, theta);
  data_array(pd, "Float64", "stress", 9, stress);
  data_array(pd, "Float64", "compression", 3, compression);
  return polydata(n, pts, "Verts", n, conn, offs, pd, "");
}

std::string vtp_contacts(const dem_world* w) {
  const uint64_t step = dem_world_step(w);
  std::string pts, conn, offs, kind, fn, fs, sliding, diss, overlap;
  size_t n_pts = 0, n_lines = 0;
  auto line = [&](double ax, double ay, double bx, double by, int k, double f_n, double f_s, int sl, double d, double h) {
    num(pts, ax);
    num(pts, ay);
    pts += "0 ";
    num(pts, bx);
    num(pts, by);
    pts += "0 ";
    append_u64(conn, n_pts);
    conn += ' ';
    append_u64(conn, n_pts + 1);
    conn += ' ';
    n_pts += 2;
    ++n_lines;
    append_u64(offs, 2 * n_lines);
    offs += ' ';
    append_u64(kind, static_cast<uint64_t>(k));
    kind += ' ';
    num(fn, f_n);
    num(fs, f_s);
    append_u64(sliding, static_cast<uint64_t>(sl));
    sliding += ' ';
    num(diss, d);
    num(overlap, h);
  };
  dem_contact_cursor cur;
  std::memset(&cur, 0, sizeof cur);
  for (;;) {
    dem_contact c;
    const dem_status st = dem_contact_next(w, &cur, &c);
    if (st == DEM_END) break;
    check(st, "dem_contact_next", step);
    dem_disc_state d;
    check(dem_get_disc(w, c.i, &d), "dem_get_disc", step);
    if (c.kind == DEM_CONTACT_DISC) {  // centre i to centre j, unwrapped across a period
      dem_disc_state e;
      check(dem_get_disc(w, c.j, &e), "dem_get_disc", step);
      const double dist = d.r + e.r - c.overlap;
      line(d.x, d.y, d.x + dist * c.nx, d.y + dist * c.ny, 0, c.fn, c.fs, c.sliding, c.dissipation, c.overlap);
    } else {  // centre to the wall line
      const double dist = d.r - c.overlap;
      line(d.x, d.y, d.x + dist * c.nx, d.y + dist * c.ny, 1, c.fn, c.fs, c.sliding, c.dissipation, c.overlap);
    }
  }
  dem_wall_state wl[DEM_WALL_COUNT];
  for (int k = 0; k < DEM_WALL_COUNT; ++k) check(dem_get_wall(w, static_cast<dem_wall>(k), &wl[k]), "dem_get_wall", step);
  dem_params p;
  check(dem_world_get_params(w, &p), "dem_world_get_params", step);
  const double x0 = wl[DEM_WALL_LEFT].present ? wl[DEM_WALL_LEFT].position : p.box_left;
  const double x1 = wl[DEM_WALL_RIGHT].present ? wl[DEM_WALL_RIGHT].position : p.box_right;
  const double y0 = wl[DEM_WALL_BOTTOM].position, y1 = wl[DEM_WALL_TOP].position;
  if (wl[DEM_WALL_LEFT].present) line(x0, y0, x0, y1, 2, 0, 0, 0, 0, 0);
  if (wl[DEM_WALL_RIGHT].present) line(x1, y0, x1, y1, 2, 0, 0, 0, 0, 0);
  line(x0, y0, x1, y0, 2, 0, 0, 0, 0, 0);
  line(x0, y1, x1, y1, 2, 0, 0, 0, 0, 0);
  std::string cd;
  data_array(cd, "Int32", "kind", 1, kind);  // 0 disc-disc, 1 disc-wall, 2 a wall
  data_array(cd, "Float64", "fn", 1, fn);
  data_array(cd, "Float64", "fs", 1, fs);
  data_array(cd, "Int32", "sliding", 1, sliding);
  data_array(cd, "Float64", "dissipation", 1, diss);
  data_array(cd, "Float64", "overlap", 1, overlap);
  return polydata(n_pts, pts, "Lines", n_lines, conn, offs, "", cd);
}

void VtkSeries::open(const std::string& dir) {
  const std::string why = dir_problem(dir);
  if (!why.empty()) throw UsageError("vtk=" + dir + ": " + why);
  dir_ = dir;
}

void VtkSeries::write_frame(const dem_world* w, uint64_t step, std::vector<dem_stress>& scratch) {
  for (int part = 0; part < 2; ++part) {
    const std::string path = dir_ + "/" + step_name(part ? "contacts" : "discs", step);
    const std::string why = write_file_atomic(path, part ? vtp_contacts(w) : vtp_discs(w, scratch), /*sync=*/false);
    if (!why.empty()) throw RunError("vtk=" + dir_ + ": " + why);
  }
}

void VtkSeries::finish(double dt) {
  std::vector<uint64_t> steps;
  if (DIR* d = opendir(dir_.c_str())) {
    while (dirent* e = readdir(d)) {
      unsigned long long s = 0;
      char tail[8] = {0};
      if (std::sscanf(e->d_name, "discs_%llu.%4s", &s, tail) == 2 && std::strcmp(tail, "vtp") == 0) steps.push_back(s);
    }
    closedir(d);
  }
  std::sort(steps.begin(), steps.end());
  std::string pvd =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (uint64_t s : steps) {
    for (int part = 0; part < 2; ++part) {
      pvd += "    <DataSet timestep=\"";
      append_double(pvd, static_cast<double>(s) * dt);
      pvd += "\" part=\"" + std::to_string(part) + "\" file=\"" + step_name(part ? "contacts" : "discs", s) + "\"/>\n";
    }
  }
  pvd += "  </Collection>\n</VTKFile>\n";
  const std::string why = write_file_atomic(dir_ + "/run.pvd", pvd);
  if (!why.empty()) throw RunError("vtk=" + dir_ + ": " + why);
}

}  // namespace demsim
