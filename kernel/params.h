// params.h - dem_params and dem_protocol_def from their one table (param_table.h):
// defaults, checks that name the refused field, conversion to the number type.
#ifndef DEM_PARAMS_H
#define DEM_PARAMS_H

#include "dem.h"
#include "world.h"

namespace dem {

// One row of the table, as data (the C ABI's dem_param_info, plus the flags and rules).
struct ParamRow {
  dem_param_info info;
  unsigned flags;           // k* of param_table.h
  const char* rule_range;   // the rule a value outside [min, max] breaks
};

// The rows of group 0 (dem_params) then group 1 (dem_protocol_def).
const ParamRow* param_rows(uint32_t* count);

inline void refuse(dem_refusal* why, const char* field, const char* rule) {
  if (why && !why->field[0]) {  // the first refusal wins
    why->field = field;
    why->rule = rule;
  }
}
inline dem_refusal no_refusal() { return dem_refusal{"", ""}; }

dem_params params_default();
// Every check of a definition that does not depend on the number type.
dem_status params_check(const dem_params* p, dem_refusal* why);
// The definition in R (checked first by params_check): DEM_ERR_RANGE when a value does not
// fit R or a positive constant rounds to 0 (the field named); nothing written then.
template <class R>
dem_status params_convert(const dem_params& d, Params<R>* out, dem_refusal* why);

dem_protocol_def protocol_default();
dem_status protocol_check(const dem_protocol_def* q, dem_refusal* why);
template <class R>
dem_status protocol_convert(const dem_protocol_def& d, Protocol<R>* out, dem_refusal* why);

// Whether the definition uses nothing beyond the paper's model: the coulomb law, walls of
// the disc material (the state hash then leaves the extension block out: state.h).
bool params_legacy(const dem_params& d);

}  // namespace dem
#endif
