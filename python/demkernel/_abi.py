"""ctypes mirror of kernel/include/dem.h: the structs, the functions, the library.

The struct layouts are checked against the C compiler's by host_tests/test_python.py
(build/abi_layout prints every sizeof and offsetof). dem_params and dem_protocol_def
are not mirrored field by field: their fields come from the kernel's own parameter
table (dem_param_count / dem_param_get: key, offset, type), so a new parameter needs
no change here.
"""
import ctypes
import ctypes.util
import os

c_double, c_uint32, c_uint64, c_int, c_size_t = (ctypes.c_double, ctypes.c_uint32, ctypes.c_uint64,
                                                 ctypes.c_int, ctypes.c_size_t)


def _struct(name, fields):
    return type(name, (ctypes.Structure,), {"_fields_": fields})


Capacities = _struct("dem_capacities", [("max_discs", c_uint32), ("max_pairs", c_uint32), ("max_cells", c_uint32)])
Refusal = _struct("dem_refusal", [("field", ctypes.c_char_p), ("rule", ctypes.c_char_p)])
ParamInfo = _struct("dem_param_info", [
    ("key", ctypes.c_char_p), ("field", ctypes.c_char_p), ("group", c_int), ("type", c_int), ("offset", c_size_t),
    ("default", c_double), ("min", c_double), ("max", c_double), ("min_open", c_int), ("choices", ctypes.c_char_p),
    ("follows", ctypes.c_char_p), ("front_end", c_int), ("affects_results", c_int), ("help", ctypes.c_char_p)])
DiscDef = _struct("dem_disc_def", [(n, c_double) for n in ("x", "y", "r", "m", "inertia", "theta", "vx", "vy", "omega")])
DiscState = _struct("dem_disc_state", [(n, c_double) for n in
                                       ("x", "y", "theta", "vx", "vy", "omega", "ax", "ay", "alpha", "r", "m", "inertia")])
WallState = _struct("dem_wall_state", [("position", c_double), ("ux", c_double), ("uy", c_double), ("fx", c_double),
                                       ("fy", c_double), ("present", c_int)])
RsaDef = _struct("dem_rsa_def", [
    ("r", c_double), ("m", c_double), ("inertia", c_double), ("max_failures", c_uint32), ("max_discs", c_uint32),
    ("radii", ctypes.POINTER(c_double)), ("n_radii", c_uint32), ("density", c_double)])
DriveState = _struct("dem_drive_state", [(n, c_double) for n in (
    "belt_travel", "spring_end", "spring_stretch", "spring_force", "belt_velocity", "wall_velocity", "normal_load",
    "wall_mass")] + [("n_glued_bottom", c_uint32), ("n_glued_top", c_uint32), ("n_released", c_uint32)])
Stats = _struct("dem_stats", [
    ("step", c_uint64), ("time", c_double), ("phase", c_int), ("n_discs", c_uint32), ("n_contacts", c_uint32),
    ("n_wall_contacts", c_uint32), ("n_sliding", c_uint32), ("n_pairs", c_uint32), ("n_rebuilds", c_uint64),
    ("kinetic_energy", c_double), ("max_speed", c_double), ("warnings", c_uint32), ("first_warning_step", c_uint64),
    ("deep_overlap_step", c_uint64), ("rest_timeout_step", c_uint64), ("n_rechecks", c_uint64)])
Halt = _struct("dem_halt", [
    ("status", c_int), ("step", c_uint64), ("kind", c_int), ("i", c_uint32), ("j", c_uint32), ("overlap", c_double),
    ("ratio", c_double), ("dt_max", c_double), ("dt_max_radius", c_double)])
Contact = _struct("dem_contact", [
    ("kind", c_int), ("i", c_uint32), ("j", c_uint32), ("cx", c_double), ("cy", c_double), ("nx", c_double),
    ("ny", c_double), ("overlap", c_double), ("fn", c_double), ("fs", c_double), ("sliding", c_int),
    ("dissipation", c_double)])
ContactCursor = _struct("dem_contact_cursor", [("stamp", c_uint64), ("stage", c_uint32), ("index", c_uint32)])
Stress = _struct("dem_stress", [(n, c_double) for n in ("s11", "s12", "s21", "s22", "p1", "p2", "dir_x", "dir_y")])
Ledger = _struct("dem_ledger", [("start_step", c_uint64)] + [(n, c_double) for n in (
    "w_walls", "e_kinetic", "e_elastic", "e_initial", "d_friction_dd", "d_friction_dw", "d_viscous", "e_residual",
    "step_w_walls", "step_d_friction_dd", "step_d_friction_dw", "step_d_viscous")])

STRUCTS = {s.__name__: s for s in (Capacities, Refusal, ParamInfo, DiscDef, DiscState, WallState, RsaDef, DriveState,
                                   Stats, Halt, Contact, ContactCursor, Stress, Ledger)}

PARAM_REAL, PARAM_ENUM, PARAM_INT, PARAM_U64 = 0, 1, 2, 3


def _find_library():
    """DEMKERNEL_LIB, else the installed library (_paths.py, written by make install),
    else the build tree's build/libdem.so, else the loader's search path."""
    env = os.environ.get("DEMKERNEL_LIB")
    if env:
        return env
    here = os.path.dirname(os.path.abspath(__file__))
    try:
        from . import _paths  # written by make install
        candidate = os.path.join(_paths.LIBDIR, "libdem.so")
        if os.path.exists(candidate):
            return candidate
    except ImportError:
        pass
    candidate = os.path.join(here, "..", "..", "build", "libdem.so")
    if os.path.exists(candidate):
        return os.path.normpath(candidate)
    found = ctypes.util.find_library("dem")
    if found:
        return found
    raise OSError("demkernel: libdem.so not found (run make, or set DEMKERNEL_LIB=/path/to/libdem.so)")


LIBRARY_PATH = _find_library()
lib = ctypes.CDLL(LIBRARY_PATH)


def _sizeof_group(group):
    """sizeof(dem_params) (group 0) or sizeof(dem_protocol_def) (1) from the parameter
    table: every member is a row, all at most 8 bytes, the struct aligned to 8."""
    end = 0
    for k in range(lib.dem_param_count()):
        p = lib.dem_param_get(k).contents
        if p.group == group:
            end = max(end, p.offset + (8 if p.type in (PARAM_REAL, PARAM_U64) else 4))
    return (end + 7) // 8 * 8


def _opaque(name, size):
    return type(name, (ctypes.Structure,), {"_fields_": [("words", c_uint64 * (size // 8))]})


def _sig(name, restype, *argtypes):
    f = getattr(lib, name)
    f.restype = restype
    f.argtypes = list(argtypes)
    return f


P = ctypes.POINTER
vp = ctypes.c_void_p
_sig("dem_param_count", c_uint32)
_sig("dem_param_get", P(ParamInfo), c_uint32)
Params = _opaque("dem_params", _sizeof_group(0))
ProtocolDef = _opaque("dem_protocol_def", _sizeof_group(1))
STRUCTS["dem_params"] = Params
STRUCTS["dem_protocol_def"] = ProtocolDef

_sig("dem_status_str", ctypes.c_char_p, c_int)
_sig("dem_phase_str", ctypes.c_char_p, c_int)
_sig("dem_default_params", Params)
_sig("dem_params_check", c_int, P(Params), P(Refusal))
_sig("dem_default_capacities", Capacities, c_uint32)
_sig("dem_world_bytes", c_size_t, P(Capacities))
_sig("dem_world_align", c_size_t)
_sig("dem_world_init_caps", c_int, vp, c_size_t, P(Params), P(Capacities), P(vp))
_sig("dem_world_get_params", c_int, vp, P(Params))
_sig("dem_world_get_capacities", c_int, vp, P(Capacities))
_sig("dem_default_disc_def", DiscDef)
_sig("dem_add_disc", c_int, vp, P(DiscDef), P(c_uint32))
_sig("dem_set_disc", c_int, vp, c_uint32, P(DiscDef))
_sig("dem_move_disc", c_int, vp, c_uint32, c_double, c_double)
_sig("dem_disc_count", c_uint32, vp)
_sig("dem_get_disc", c_int, vp, c_uint32, P(DiscState))
_sig("dem_get_wall", c_int, vp, c_int, P(WallState))
_sig("dem_set_wall_velocity", c_int, vp, c_int, c_double, c_double)
_sig("dem_default_rsa_def", RsaDef)
_sig("dem_fill_rsa", c_int, vp, P(RsaDef), P(c_uint32))
_sig("dem_default_protocol_def", ProtocolDef)
_sig("dem_protocol_check", c_int, P(ProtocolDef), P(Refusal))
_sig("dem_protocol_start", c_int, vp, P(ProtocolDef))
_sig("dem_protocol_stop", c_int, vp)
_sig("dem_get_drive", c_int, vp, P(DriveState))
_sig("dem_world_phase", c_int, vp)
_sig("dem_phase_start_step", c_uint64, vp)
_sig("dem_world_step", c_uint64, vp)
_sig("dem_world_warnings", c_uint32, vp)
_sig("dem_step", c_int, vp, c_uint32, P(c_uint32))
_sig("dem_step_joined", c_int, vp, c_uint32, P(c_uint32))
_sig("dem_get_stats", c_int, vp, P(Stats))
_sig("dem_get_halt", c_int, vp, P(Halt))
_sig("dem_last_refusal", c_int, vp, P(Refusal))
_sig("dem_contact_next", c_int, vp, P(ContactCursor), P(Contact))
_sig("dem_reset_contact_dissipation", c_int, vp)
_sig("dem_get_stresses", c_int, vp, P(Stress), c_uint32)
_sig("dem_get_box_stress", c_int, vp, P(c_double))
_sig("dem_get_ledger", c_int, vp, P(Ledger))
_sig("dem_state_hash", c_int, vp, P(c_uint64))
_sig("dem_snapshot_size", c_int, vp, P(c_size_t))
_sig("dem_snapshot_save", c_int, vp, vp, c_size_t, P(c_size_t))
_sig("dem_snapshot_load", c_int, vp, c_size_t, vp, c_size_t, P(vp))
_sig("dem_snapshot_capacities", c_int, vp, c_size_t, P(Capacities), P(Capacities))
_sig("dem_fp_env_ok", c_int)
