// params.cpp - the table of param_table.h as rows, and what is generated from it:
// defaults, checks naming the refused field, conversion to the number type, the C ABI's
// parameter listing.
#include "params.h"

#include <stddef.h>

#include "fixed.h"
#include "param_table.h"

namespace dem {

namespace {

// clang-format off
#define DEM_RULE_REAL(mn, mo) ((mo) ? "must be > " #mn : "must be >= " #mn)
#define DEM_ROW(group, type, kind, fld, key, def, mn, mo, mx, flags, ch, fol, help) \
  ParamRow{dem_param_info{key, #fld, group, DEM_PARAM_##kind, offsetof(type, fld), static_cast<double>(def), \
                          static_cast<double>(mn), static_cast<double>(mx), mo, ch, fol, \
                          ((flags) & kNoKey) ? 0 : 1, ((flags) & kCache) ? 0 : 1, help}, \
           (flags), \
           DEM_PARAM_##kind == DEM_PARAM_REAL ? DEM_RULE_REAL(mn, mo) \
           : DEM_PARAM_##kind == DEM_PARAM_ENUM ? "must be one of " ch \
           : "must be an integer in [" #mn ", " #mx "]"},
#define DEM_PARAM_ROW(...) DEM_ROW(0, dem_params, __VA_ARGS__)
#define DEM_PROTOCOL_ROW(...) DEM_ROW(1, dem_protocol_def, __VA_ARGS__)
const ParamRow kRows[] = {DEM_PARAMS_TABLE(DEM_PARAM_ROW) DEM_PROTOCOL_TABLE(DEM_PROTOCOL_ROW)};
// clang-format on
constexpr uint32_t kRowCount = sizeof kRows / sizeof kRows[0];

double read_real(const void* s, size_t off) {
  double v;
  __builtin_memcpy(&v, static_cast<const unsigned char*>(s) + off, sizeof v);
  return v;
}
int read_int(const void* s, size_t off) {  // an int or a C enum, by its bytes
  int v;
  __builtin_memcpy(&v, static_cast<const unsigned char*>(s) + off, sizeof v);
  return v;
}

// The checks of one row against the struct s of its group.
dem_status check_row(const ParamRow& row, const void* s, dem_refusal* why) {
  const dem_param_info& f = row.info;
  switch (f.type) {
    case DEM_PARAM_REAL: {
      const double v = read_real(s, f.offset);
      if (!is_finite(v)) {
        refuse(why, f.field, "must be finite");
        return DEM_ERR_NOT_FINITE;
      }
      if ((f.min_open ? !(v > f.min) : !(v >= f.min)) || v > f.max) {
        refuse(why, f.field, row.rule_range);
        return DEM_ERR_RANGE;
      }
      return DEM_OK;
    }
    case DEM_PARAM_ENUM:
    case DEM_PARAM_INT: {
      const int v = read_int(s, f.offset);
      if (v < f.min || v > f.max) {
        refuse(why, f.field, row.rule_range);
        return DEM_ERR_RANGE;
      }
      return DEM_OK;
    }
    default: return DEM_OK;  // U64: any value
  }
}

// A checked input in R (fixed point: |v| must round below 2^31; a row flagged kPos or
// kNz must not round a positive value to 0).
template <class R>
struct Conv {
  dem_refusal* why;
  dem_status status;
  R get(double v, unsigned flags, const char* field) {
    R r = R(0);
    bool ok = true;
    if constexpr (Num<R>::kFloatingPoint) {
      r = Num<R>::from_double(v);
    } else {
      ok = Fixed::from_double_checked(v, &r);
    }
    const bool positive = (flags & kPos) || ((flags & kNz) && v > 0.0);
    if (!ok || (positive && !(r > R(0)))) {
      if (status == DEM_OK) {
        status = DEM_ERR_RANGE;
        refuse(why, field, ok ? "rounds to 0 in the fixed-point type" : "does not fit the fixed-point type");
      }
    }
    return r;
  }
};

template <class R>
bool material_finish(Material<R>* m) {
  const R one = Num<R>::from_int(1);
  m->inv_cs = m->cs > R(0) ? one / m->cs : R(0);
  m->inv_v0 = one / m->v0;
  m->rate_c = m->ck * m->cs / m->v0;
  return is_finite(m->inv_cs) && is_finite(m->inv_v0) && is_finite(m->rate_c);
}

bool same_material(const dem_material& a, const dem_material& b) {
  return a.cn == b.cn && a.cs == b.cs && a.ck == b.ck && read_int(&a.friction_law, 0) == read_int(&b.friction_law, 0) &&
         a.ck_kinetic == b.ck_kinetic && a.v0 == b.v0;
}

}  // namespace

// Every REAL row flagged kConv goes to the member of the same name in Params<R> or
// Protocol<R> (p, from the definition d, through the checked conversion in).
#define DEM_CONV_REAL(fld, flags)                                             \
  if constexpr (((flags) & kConv) != 0) {                                     \
    if (!((flags) & kWall) || own_walls) p.fld = in.get(d.fld, (flags), #fld); \
  }
#define DEM_CONV_ENUM(fld, flags)
#define DEM_CONV_INT(fld, flags)
#define DEM_CONV_U64(fld, flags)
#define DEM_CONV(kind, fld, key, def, mn, mo, mx, flags, ch, fol, help) DEM_CONV_##kind(fld, flags)

const ParamRow* param_rows(uint32_t* count) {
  *count = kRowCount;
  return kRows;
}

// Every field of group g in the struct s at its default.
void fill_defaults(int g, void* s) {
  for (const ParamRow& r : kRows) {
    if (r.info.group != g) continue;
    unsigned char* at = static_cast<unsigned char*>(s) + r.info.offset;
    switch (r.info.type) {
      case DEM_PARAM_REAL: __builtin_memcpy(at, &r.info.def, sizeof(double)); break;
      case DEM_PARAM_U64: {
        const uint64_t v = static_cast<uint64_t>(r.info.def);
        __builtin_memcpy(at, &v, sizeof v);
        break;
      }
      default: {
        const int v = static_cast<int>(r.info.def);
        __builtin_memcpy(at, &v, sizeof v);
        break;
      }
    }
  }
}

dem_params params_default() {
  dem_params p;
  __builtin_memset(&p, 0, sizeof p);
  fill_defaults(0, &p);
  return p;
}

dem_protocol_def protocol_default() {
  dem_protocol_def q;
  __builtin_memset(&q, 0, sizeof q);
  fill_defaults(1, &q);
  return q;
}

dem_status protocol_check(const dem_protocol_def* q, dem_refusal* why) {
  if (!q) return DEM_ERR_NULL;
  for (const ParamRow& r : kRows) {
    if (r.info.group != 1 || r.info.type != DEM_PARAM_REAL) continue;
    if (!is_finite(read_real(q, r.info.offset))) {
      refuse(why, r.info.field, "must be finite");
      return DEM_ERR_NOT_FINITE;
    }
  }
  for (const ParamRow& r : kRows) {
    if (r.info.group != 1) continue;
    const dem_status s = check_row(r, q, why);
    if (s != DEM_OK) return s;
  }
  return DEM_OK;
}

template <class R>
dem_status protocol_convert(const dem_protocol_def& d, Protocol<R>* out, dem_refusal* why) {
  Conv<R> in{why, DEM_OK};
  Protocol<R> p;
  __builtin_memset(&p, 0, sizeof p);
  const bool own_walls = true;  // (no wall rows in the protocol)
  DEM_PROTOCOL_TABLE(DEM_CONV)
  if (in.status != DEM_OK) return in.status;
  p.drive = read_int(&d.drive, 0);
  p.confine = read_int(&d.confine, 0);
  p.wall_rough = read_int(&d.wall_rough, 0);
  *out = p;
  return DEM_OK;
}

dem_status params_check(const dem_params* p, dem_refusal* why) {
  if (!p) return DEM_ERR_NULL;
  const bool own_walls = read_int(&p->wall_follows_disc, 0) == 0;
  // Finiteness first for every field, then the ranges (a NaN anywhere is NOT_FINITE).
  for (const ParamRow& r : kRows) {
    if (r.info.group != 0 || r.info.type != DEM_PARAM_REAL) continue;
    if ((r.flags & kWall) && !own_walls) continue;  // ignored: the walls follow the discs
    if (!is_finite(read_real(p, r.info.offset))) {
      refuse(why, r.info.field, "must be finite");
      return DEM_ERR_NOT_FINITE;
    }
  }
  for (const ParamRow& r : kRows) {
    if (r.info.group != 0) continue;
    if ((r.flags & kWall) && !own_walls) continue;
    const dem_status s = check_row(r, p, why);
    if (s != DEM_OK) return s;
  }
  if (!(p->box_right > p->box_left)) {
    refuse(why, "box_right", "must be > box_left");
    return DEM_ERR_RANGE;
  }
  if (!(p->box_top > p->box_bottom)) {
    refuse(why, "box_top", "must be > box_bottom");
    return DEM_ERR_RANGE;
  }
  // Kinetic friction is not above static (checked where the law reads it).
  if (read_int(&p->disc.friction_law, 0) == DEM_FRICTION_STATIC_KINETIC && p->disc.ck_kinetic > p->disc.ck) {
    refuse(why, "disc.ck_kinetic", "must be <= disc.ck (kinetic friction is not above static)");
    return DEM_ERR_RANGE;
  }
  if (own_walls && read_int(&p->wall.friction_law, 0) == DEM_FRICTION_STATIC_KINETIC &&
      p->wall.ck_kinetic > p->wall.ck) {
    refuse(why, "wall.ck_kinetic", "must be <= wall.ck (kinetic friction is not above static)");
    return DEM_ERR_RANGE;
  }
#if DEM_TINY
  {  // world.h: what this build has
    struct Need {
      const char* field;
      int value, want;
      const char* why;
    };
    const Need need[] = {
        {"number", read_int(&p->number, 0), DEM_NUMBER_FIXED, "must be fixed: this build (DEM_TINY) has fixed point only"},
        {"normal_law", read_int(&p->normal_law, 0), DEM_NORMAL_LINEAR, "must be linear in this build (DEM_TINY)"},
        {"lever", read_int(&p->lever, 0), DEM_LEVER_RADIUS, "must be radius in this build (DEM_TINY)"},
        {"disc.friction_law", read_int(&p->disc.friction_law, 0), DEM_FRICTION_COULOMB,
         "must be coulomb in this build (DEM_TINY)"},
        {"wall.friction_law", own_walls ? read_int(&p->wall.friction_law, 0) : DEM_FRICTION_COULOMB,
         DEM_FRICTION_COULOMB, "must be coulomb in this build (DEM_TINY)"},
    };
    for (const Need& n : need) {
      if (n.value != n.want) {
        refuse(why, n.field, n.why);
        return DEM_ERR_RANGE;
      }
    }
  }
#endif
  if (read_int(&p->number, 0) == DEM_NUMBER_FIXED) {
    const int simd = read_int(&p->simd, 0);
    if (simd == DEM_SIMD_SSE2 || simd == DEM_SIMD_AVX2) {
      refuse(why, "simd", "must be auto, scalar or avx512 for the fixed-point type (it has no SSE2 or AVX2 lanes)");
      return DEM_ERR_RANGE;
    }
  }
  return DEM_OK;
}

template <class R>
dem_status params_convert(const dem_params& d, Params<R>* out, dem_refusal* why) {
  Conv<R> in{why, DEM_OK};
  Params<R> p;
  __builtin_memset(&p, 0, sizeof p);
  const bool own_walls = d.wall_follows_disc == 0;
  DEM_PARAMS_TABLE(DEM_CONV)
  in.get(d.box_left, 0, "box_left");
  in.get(d.box_right, 0, "box_right");
  in.get(d.box_bottom, 0, "box_bottom");
  in.get(d.box_top, 0, "box_top");
  if (in.status != DEM_OK) return in.status;
  p.disc.friction = read_int(&d.disc.friction_law, 0);
  if (own_walls) {
    p.wall.friction = read_int(&d.wall.friction_law, 0);
  } else {
    p.wall = p.disc;
  }
  p.period = in.get(d.box_right, 0, "box_right") - in.get(d.box_left, 0, "box_left");
  if (!material_finish(&p.disc)) {
    refuse(why, "disc", "1/cs, 1/v0 or ck cs / v0 does not fit the number type");
    return DEM_ERR_RANGE;
  }
  if (!material_finish(&p.wall)) {
    refuse(why, "wall", "1/cs, 1/v0 or ck cs / v0 does not fit the number type");
    return DEM_ERR_RANGE;
  }
  if (!is_finite(p.period)) {
    refuse(why, "box_right", "box_right - box_left does not fit the number type");
    return DEM_ERR_RANGE;
  }
  p.integrator = read_int(&d.integrator, 0);
  p.normal_law = read_int(&d.normal_law, 0);
  p.lever = read_int(&d.lever, 0);
  p.periodic_x = d.periodic_x;
  p.number = read_int(&d.number, 0);
  p.seed = d.seed;
  *out = p;
  return DEM_OK;
}

bool params_legacy(const dem_params& d) {
  if (read_int(&d.disc.friction_law, 0) != DEM_FRICTION_COULOMB) return false;
  return d.wall_follows_disc != 0 || same_material(d.wall, d.disc);
}

template dem_status params_convert<double>(const dem_params&, Params<double>*, dem_refusal*);
template dem_status params_convert<Fixed>(const dem_params&, Params<Fixed>*, dem_refusal*);
template dem_status protocol_convert<double>(const dem_protocol_def&, Protocol<double>*, dem_refusal*);
template dem_status protocol_convert<Fixed>(const dem_protocol_def&, Protocol<Fixed>*, dem_refusal*);

}  // namespace dem
