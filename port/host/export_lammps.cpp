// export_lammps.cpp - `demsim export-lammps` (export_lammps.h).
#include "export_lammps.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <utility>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include "csv_out.h"
#include "errors.h"
#include "exp_file.h"
#include "experiment.h"
#include "files.h"
#include "kernel_check.h"
#include "keys.h"
#include "numfmt.h"

namespace demsim {
namespace {

std::string num(double v) { return format_double(v); }  // round-trip

const char* law_name(int law) {
  return law == DEM_FRICTION_RATE_CAPPED ? "rate_capped" : law == DEM_FRICTION_RATE ? "rate"
         : law == DEM_FRICTION_STATIC_KINETIC ? "static_kinetic" : "coulomb";
}

std::string short_num(double v) {  // for the reader
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}


}  // namespace

int execute_export_lammps(const std::vector<std::string>& args_in) {
  if (args_in.empty()) throw UsageError("usage: demsim export-lammps DIR [run keys ...] [at=shear|now] [steps=N] | DIR from=CHECKPOINT");
  const std::string dir = args_in[0];
  std::string from, at = "shear";
  uint64_t steps = 0;
  bool steps_given = false, at_given = false;
  std::vector<std::string> keys;
  for (size_t k = 1; k < args_in.size(); ++k) {
    const std::string& a = args_in[k];
    if (a.compare(0, 5, "from=") == 0) {
      from = a.substr(5);
    } else if (a.compare(0, 3, "at=") == 0) {
      at = a.substr(3);
      at_given = true;
      if (at != "shear" && at != "now") throw UsageError("export-lammps: at=" + quoted(at) + ": shear or now");
    } else if (a.compare(0, 6, "steps=") == 0) {
      // LAMMPS's run takes at most 2^31 - 1 steps.
      if (parse_whole(a.substr(6), 2147483647ull, steps) || steps == 0)
        throw UsageError("export-lammps: steps=N takes a count from 1 to 2147483647 (LAMMPS's run)");
      steps_given = true;
    } else {
      keys.push_back(a);
    }
  }
  if (!from.empty() && !keys.empty()) throw UsageError("export-lammps: from=CHECKPOINT takes no run keys (the checkpoint has them)");
  if (!from.empty() && at_given) throw UsageError("export-lammps: from=CHECKPOINT exports where the checkpoint left the run: no at=");
  for (const std::string& a : keys)
    if (output_key_of(a)) throw UsageError("export-lammps: " + quoted(a) + ": no outputs (the deck is the output)");
  struct stat st;
  const bool dir_exists = stat(dir.c_str(), &st) == 0;
  if (dir_exists && !S_ISDIR(st.st_mode)) throw UsageError("export-lammps: " + dir + ": not a directory");

  // The world: from the checkpoint, or built as demsim run builds it.
  OpenedCheckpoint oc;
  RunPlan plan;
  std::unique_ptr<WorldMemory> mem;
  dem_world* w = nullptr;
  if (!from.empty()) {
    oc = open_checkpoint(from, {});
    plan = oc.plan;
    w = oc.world;
  } else {
    plan = plan_run(run_settings(keys));
    mem.reset(new WorldMemory(plan.caps));
    w = build_plan_world(plan, mem->data(), mem->bytes());
    if (at == "shear") {
      while (dem_world_phase(w) != DEM_PHASE_SHEAR) {
        if (dem_world_step(w) >= plan.max_steps) throw RunError("export-lammps: max_steps reached before the shear phase");
        uint32_t done = 0;
        check(dem_step(w, 1, &done), "dem_step", dem_world_step(w) + 1, w);
      }
    }
  }
  const dem_params& p = plan.params;
  if (p.integrator != DEM_INTEGRATOR_CENTRAL)
    throw UsageError("export-lammps: integrator=euler has no LAMMPS counterpart (fix nve/sphere is velocity Verlet, "
                     "the central difference's sequence)");
  const dem_protocol_def& q = plan.protocol;
  const uint64_t step0 = dem_world_step(w);
  const bool shearing = dem_world_phase(w) == DEM_PHASE_SHEAR;
  if (!steps_given) {
    const double left = shearing ? plan.shear_time - static_cast<double>(step0 - dem_phase_start_step(w)) * p.dt
                                 : plan.shear_time;
    if (!(left > 0.5 * p.dt))
      throw UsageError("export-lammps: the run's shear is over at step " + std::to_string(step0) +
                       ": say how long the deck runs (steps=N)");
    steps = static_cast<uint64_t>(std::llround(left / p.dt));
  }

  // What LAMMPS's granular styles cannot carry: said in the deck and on stderr.
  std::vector<std::string> lost;
  lost.push_back("demsim's tangential history rule: gran/hooke/history projects the history of a turning contact "
                 "(shortening it), demsim keeps its length, an O(dt) difference (docs/lammps.md)");
  if (p.disc.friction_law != DEM_FRICTION_COULOMB || p.wall.friction_law != DEM_FRICTION_COULOMB)
    lost.push_back("friction_law " + std::string(law_name(p.disc.friction_law)) + ", friction_law_wall " +
                   law_name(p.wall.friction_law) + ": LAMMPS's gran/hooke/history and wall/gran are Coulomb's (xmu = ck)");
  if (p.cv_rot != 0.0) lost.push_back("cv_rot = " + num(p.cv_rot) + ": fix viscous damps translation only");
  if (p.number == DEM_NUMBER_FIXED) lost.push_back("number=fixed: LAMMPS computes in double");
  if (p.normal_law != DEM_NORMAL_LINEAR) lost.push_back("normal_law=hertz: exported as linear (gran/hertz/history scales Kt too)");
  if (p.lever != DEM_LEVER_RADIUS) lost.push_back("lever=contact: LAMMPS's lever is the radius");
  if (q.drive != DEM_DRIVE_VELOCITY || q.confine != DEM_CONFINE_VOLUME || q.wall_rough != DEM_WALL_SMOOTH)
    lost.push_back("drive/confine/wall_rough beyond the paper's: the deck shears at the belts' velocity with fixed walls");
  if (!shearing)
    lost.push_back(std::string("the protocol's ") + dem_phase_str(dem_world_phase(w)) +
                   " phase: the state is exported before the shear, and the deck shears it at once (no consolidation or rest)");
  if (p.wall.cn != p.disc.cn || p.wall.cs != p.disc.cs || p.wall.ck != p.disc.ck) {
    // (wall/gran takes its own constants: carried)
  }

  dem_wall_state wall[DEM_WALL_COUNT];
  for (int k = 0; k < DEM_WALL_COUNT; ++k) check(dem_get_wall(w, static_cast<dem_wall>(k), &wall[k]), "dem_get_wall", step0);
  const double x0 = p.periodic_x ? p.box_left : wall[DEM_WALL_LEFT].position;
  const double x1 = p.periodic_x ? p.box_right : wall[DEM_WALL_RIGHT].position;
  const double y0 = wall[DEM_WALL_BOTTOM].position, y1 = wall[DEM_WALL_TOP].position;
  const uint32_t n = dem_disc_count(w);

  // Velocities. demsim holds x(n), v(n - 1/2) and the acceleration a(n) of the force pass
  // at x(n); its next step drifts with v(n + 1/2) = v(n - 1/2) + a(n) dt. LAMMPS's
  // velocity Verlet first computes forces at x(n) with every history at zero (its setup:
  // the normal contact forces F_c and fix viscous's -cv v(0)) and kicks half a step, so
  // the deck gets v(0) = (v(n + 1/2) - dt/2 F_c/m) / (1 - cv dt / (2m)), which makes
  // LAMMPS's first drift v(n + 1/2) too. No torque at its setup: omega(0) = omega(n + 1/2).
  std::vector<double> fcx(n, 0.0), fcy(n, 0.0);
  uint64_t n_contacts = 0, n_history = 0;
  double fs_max = 0.0, fn_sum = 0.0, fs_sum = 0.0;
  {
    dem_contact_cursor cur{};
    dem_contact c;
    dem_status s;
    while ((s = dem_contact_next(w, &cur, &c)) == DEM_OK) {
      ++n_contacts;
      if (c.fs != 0.0) {
        ++n_history;
        fs_max = std::max(fs_max, std::fabs(c.fs));
        fn_sum = fn_sum + c.fn;
        fs_sum = fs_sum + std::fabs(c.fs);
      }
      const double fx = -c.fn * c.nx, fy = -c.fn * c.ny;  // on disc i
      fcx[c.i] += fx;
      fcy[c.i] += fy;
      if (c.kind == DEM_CONTACT_DISC) {
        fcx[c.j] -= fx;
        fcy[c.j] -= fy;
      }
    }
    if (s != DEM_END) check(s, "dem_contact_next", step0, w);
  }
  // A LAMMPS data file has no place for pair histories (only its binary restart files,
  // written by LAMMPS itself): every contact restarts from zero tangential force.
  if (n_history > 0)
    lost.insert(lost.begin(), "the tangential history: " + std::to_string(n_history) + " of " +
                                  std::to_string(n_contacts) + " contacts carry a tangential force (largest |Fs| " +
                                  short_num(fs_max) + ", sum |Fs| / sum Fn " + short_num(fs_sum / fn_sum) +
                                  " over them); in the deck each starts from zero");
  std::string data = "LAMMPS data file written by demsim export-lammps (step " + std::to_string(step0) + ")\n\n" +
                     std::to_string(n) + " atoms\n1 atom types\n\n" + num(x0) + " " + num(x1) + " xlo xhi\n" + num(y0) +
                     " " + num(y1) + " ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n";
  std::string vel = "\nVelocities\n\n";
  // state.csv: the exported state as demsim's init= reads it (v = v(n + 1/2), the
  // velocity its first step drifts with), for a run from the same state without history.
  std::string state = "x,y,r,m,I,vx,vy,omega\n";
  std::string masses;
  double m_first = 0.0;
  bool one_mass = true, uniform_inertia = true;
  for (uint32_t i = 0; i < n; ++i) {
    dem_disc_state d;
    check(dem_get_disc(w, i, &d), "dem_get_disc", step0);
    if (i == 0) m_first = d.m;
    one_mass = one_mass && d.m == m_first;
    uniform_inertia = uniform_inertia && std::fabs(d.inertia - 0.5 * d.m * d.r * d.r) <= 1e-12 * d.inertia;
    const double vx = d.vx + p.dt * d.ax, vy = d.vy + p.dt * d.ay, om = d.omega + p.dt * d.alpha;
    const double den = 1.0 - p.cv * p.dt / (2.0 * d.m);
    if (!(den > 0.0))
      throw UsageError("export-lammps: disc " + std::to_string(i) + ": m = " + num(d.m) + " <= cv dt / 2: LAMMPS's first "
                       "half kick with fix viscous cannot start from demsim's velocity");
    const std::string id = std::to_string(i + 1);
    data += id + " 1 " + num(2.0 * d.r) + " 1 " + num(d.x) + " " + num(d.y) + " 0\n";
    vel += id + " " + num((vx - 0.5 * p.dt * fcx[i] / d.m) / den) + " " + num((vy - 0.5 * p.dt * fcy[i] / d.m) / den) +
           " 0 0 0 " + num(om) + "\n";
    masses += id + " " + num(d.m) + "\n";
    state += num(d.x) + "," + num(d.y) + "," + num(d.r) + "," + num(d.m) + "," + num(d.inertia) + "," + num(vx) + "," +
             num(vy) + "," + num(om) + "\n";
  }
  if (!uniform_inertia) lost.push_back("moments of inertia other than m r^2 / 2: fix nve/sphere disc uses m r^2 / 2");

  // in.demsim
  const std::string kw = "hooke/history " + num(p.wall.cn) + " " + num(p.wall.cs) + " 0.0 0.0 " + num(p.wall.ck) + " 0";
  const double U = q.shear_speed;
  std::string in = "# LAMMPS input written by demsim export-lammps: the experiment continued from step " +
                   std::to_string(step0) + "\n# (t = " + num(static_cast<double>(step0) * p.dt) + ", phase " +
                   dem_phase_str(dem_world_phase(w)) + "), " + std::to_string(steps) +
                   " steps of shear. Run: lmp -in in.demsim, or mpirun -np N lmp -in in.demsim\n"
                   "# Not carried over (also said on stderr at the export):\n";
  for (const std::string& l : lost) in += "#   - " + l + "\n";
  in += "units           lj\ndimension       2\natom_style      sphere\n";
  in += std::string("boundary        ") + (p.periodic_x ? "p" : "f") + " f p\n";
  in += "comm_modify     vel yes\natom_modify     map array\nread_data       data.demsim\n";
  if (one_mass) {
    in += "set             type 1 mass " + num(m_first) + "\n";
  } else {
    // An atomfile variable and one set: a set command per atom would scan every atom each.
    in += "variable        m atomfile masses.demsim\nset             group all mass v_m\n";
  }
  in += "# Kn Kt gamma_n gamma_t xmu dampflag: demsim's cn, cs and ck, no contact damping.\n";
  in += "pair_style      gran/hooke/history " + num(p.disc.cn) + " " + num(p.disc.cs) + " 0.0 0.0 " + num(p.disc.ck) + " 0\n";
  in += "pair_coeff      * *\nneighbor        " + num(p.skin > 0 ? p.skin : 0.2) + " bin\n";
  in += "neigh_modify    delay 0 every 1 check yes\ntimestep        " + num(p.dt) + "\n";
  in += "fix             integ all nve/sphere disc\n";
  in += "# One fix per wall (a fix with both planes acts on the nearer only); the belts at +-U.\n";
  if (!p.periodic_x) {
    in += "fix             wleft all wall/gran " + kw + " xplane " + num(x0) + " NULL\n";
    in += "fix             wright all wall/gran " + kw + " xplane NULL " + num(x1) + "\n";
  }
  in += "fix             wbottom all wall/gran " + kw + " yplane " + num(y0) + " NULL" + " shear x " + num(U) + "\n";
  in += "fix             wtop all wall/gran " + kw + " yplane NULL " + num(y1) + " shear x " + num(-U) + "\n";
  if (p.cv > 0) in += "# demsim's viscous force -cv v (translation only).\nfix             visc all viscous " + num(p.cv) + "\n";
  in += "fix             twod all enforce2d\n";
  // demsim's series columns where LAMMPS has them: t, the kinetic energy (translation and
  // rotation, m v^2/2 + I w^2/2 summed), the walls' positions.
  // erotate/sphere takes I = 2/5 m r^2: x 5/4 for discs. LAMMPS's velocities are at full
  // steps, demsim's at half steps, so the energies differ at O(dt).
  in += "compute         tke all ke\ncompute         rke all erotate/sphere\nvariable        t equal time+" + num(static_cast<double>(step0) * p.dt) + "\n";
  in += "variable        ke_total equal c_tke+1.25*c_rke\n";
  in += "thermo          " + std::to_string(plan.output_every) + "\n";
  in += "thermo_style    custom step v_t atoms v_ke_total\nthermo_modify   lost warn norm no\n";
  in += "dump            discs all custom " + std::to_string(plan.output_every) +
        " discs.dump id x y vx vy omegaz fx fy tqz radius mass\ndump_modify     discs format float %.17g sort id\n";
  in += "run             " + std::to_string(steps) + "\n";
  // The directory only now, when everything is known: a refused export leaves nothing.
  // Each file is written whole (write_file_atomic), in.demsim last; when one fails, the
  // files of this export are removed again (and the directory, if this export made it).
  if (!dir_exists && mkdir(dir.c_str(), 0777) != 0)
    throw RunError("export-lammps: " + dir + ": cannot create the directory: " + std::strerror(errno));
  std::vector<std::pair<std::string, std::string>> files;
  if (!one_mass)
    files.emplace_back(dir + "/masses.demsim",
                       "# masses of the discs (LAMMPS atomfile: count, then id mass)\n" + std::to_string(n) + "\n" + masses);
  else
    std::remove((dir + "/masses.demsim").c_str());  // an earlier export's, which this deck does not read
  files.emplace_back(dir + "/data.demsim", data + vel);
  files.emplace_back(dir + "/state.csv", state);
  files.emplace_back(dir + "/in.demsim", in);
  for (size_t k = 0; k < files.size(); ++k) {
    const std::string why = write_file_atomic(files[k].first, files[k].second);
    if (why.empty()) continue;
    for (size_t j = 0; j < k; ++j) std::remove(files[j].first.c_str());
    if (!dir_exists) rmdir(dir.c_str());
    throw RunError("export-lammps: " + why);
  }
  std::fprintf(stderr, "demsim: export-lammps: %u discs at step %llu (%s) -> %s/in.demsim, %llu steps\n", n,
               static_cast<unsigned long long>(step0), dem_phase_str(dem_world_phase(w)), dir.c_str(),
               static_cast<unsigned long long>(steps));
  for (const std::string& l : lost) std::fprintf(stderr, "demsim: export-lammps: not carried over: %s\n", l.c_str());
  return 0;
}

}  // namespace demsim
