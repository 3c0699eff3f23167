"""demkernel: the deterministic 2D disc kernel from Python, over its C ABI (ctypes).

Standard library only; numpy arrays of discs, stresses and contacts when numpy is
importable. The library is build/libdem.so in the source tree (PYTHONPATH=python after
make), the installed one after make install, or DEMKERNEL_LIB.

    import demkernel as dk
    w = dk.World()                          # the paper's constants (dem_default_params)
    w.fill_rsa()                            # random sequential addition, r = 1, m = 1
    w.protocol_start(U=0.05)                # consolidation, rest, shear at U
    w.step(20000)
    w.state_hash(), w.stats()["phase"], w.discs()["x"]

    w = dk.experiment("paper-u0.05")        # a named experiment of demsim (or an .exp file)
    w.run_to_end()                          # to the end of its shear_time

Every kernel refusal raises DemError with the kernel's message and, for a definition,
the refused field (e.g. "disc.ck: must be >= 0").
"""
import ctypes
import math
import os

from . import _abi
from ._abi import lib

try:  # numpy views when available
    import numpy as _np
except ImportError:  # pragma: no cover - exercised on machines without numpy
    _np = None

__all__ = ["DemError", "World", "experiment", "params_info", "STATUS", "PHASES", "LIBRARY_PATH"]

LIBRARY_PATH = _abi.LIBRARY_PATH
STATUS = {k: lib.dem_status_str(k).decode() for k in range(15)}
PHASES = ("idle", "compact", "rest", "shear")
WALLS = ("left", "right", "bottom", "top")


class DemError(RuntimeError):
    """A kernel call failed: .status (the dem_status), .field and .rule when the kernel
    named a refused field."""

    def __init__(self, call, status, refusal=None):
        self.status = status
        self.field = refusal[0] if refusal else None
        self.rule = refusal[1] if refusal else None
        msg = "%s: %s" % (call, lib.dem_status_str(status).decode())
        if self.field:
            msg += " (%s: %s)" % (self.field, self.rule)
        super().__init__(msg)


def _check(call, status, refusal=None):
    if status != 0:
        raise DemError(call, status, refusal)


def _refusal_of(r):
    if r.field:
        return (r.field.decode(), (r.rule or b"").decode())
    return None


# ---- parameters: the kernel's table ---------------------------------------------------------

def params_info():
    """Every field of dem_params (group 0) and dem_protocol_def (group 1): a dict per
    key with field, group, type, offset, default, min, max, choices, follows, help."""
    out = {}
    for k in range(lib.dem_param_count()):
        p = lib.dem_param_get(k).contents
        out[p.key.decode()] = {
            "field": p.field.decode(), "group": p.group, "type": p.type, "offset": p.offset, "default": p.default,
            "min": p.min, "max": p.max, "choices": (p.choices or b"").decode().split("|") if p.choices else [],
            "follows": p.follows.decode() if p.follows else None, "front_end": bool(p.front_end),
            "help": (p.help or b"").decode()}
    return out


_INFO = params_info()
_CTYPE = {_abi.PARAM_REAL: ctypes.c_double, _abi.PARAM_ENUM: ctypes.c_int, _abi.PARAM_INT: ctypes.c_int,
          _abi.PARAM_U64: ctypes.c_uint64}


def _field(struct, info):
    return _CTYPE[info["type"]].from_buffer(struct, info["offset"])


def _set_key(params, protocol, key, value):
    info = _INFO.get(key)
    if info is None:
        raise KeyError("unknown parameter %r (demkernel.params_info() lists them)" % key)
    target = params if info["group"] == 0 else protocol
    if target is None:
        raise KeyError("parameter %r belongs to the protocol: give it to protocol_start" % key)
    if info["type"] == _abi.PARAM_ENUM and isinstance(value, str):
        if value not in info["choices"]:
            raise ValueError("%s=%s: not one of %s" % (key, value, "|".join(info["choices"])))
        value = info["choices"].index(value)
    _field(target, info).value = value


def _get_key(struct, info):
    v = _field(struct, info).value
    if info["type"] == _abi.PARAM_ENUM and 0 <= v < len(info["choices"]):
        return info["choices"][v]
    return v


def _definition(keys, group):
    """dem_default_params / dem_default_protocol_def with keys applied; a key that
    follows another (cv_rot <- cv, cn_wall <- cn ...) takes its value unless given."""
    struct = lib.dem_default_params() if group == 0 else lib.dem_default_protocol_def()
    given = dict(keys)
    if group == 0 and any(k.endswith("_wall") for k in given):
        given.setdefault("wall_follows_disc", 0)
    for k, v in given.items():
        _set_key(struct if group == 0 else None, struct if group == 1 else None, k, v)
    for k, info in _INFO.items():
        if info["group"] == group and info["follows"] and k not in given and info["follows"] in given:
            _set_key(struct if group == 0 else None, struct if group == 1 else None, k,
                     _get_key(struct, _INFO[info["follows"]]))
    return struct


def _array(rows, ctype):
    """rows (a ctypes array of structs) as a numpy structured array, or a list of dicts."""
    names = [f[0] for f in ctype._fields_]
    if _np is not None:
        return _np.frombuffer(bytes(rows), dtype=_dtype(ctype), count=len(rows)).copy()
    return [{n: getattr(r, n) for n in names} for r in rows]


_NP_OF = {ctypes.c_double: "f8", ctypes.c_uint32: "u4", ctypes.c_int: "i4", ctypes.c_uint64: "u8"}


def _dtype(ctype):
    """The numpy dtype of a ctypes struct: its fields at their offsets."""
    fields = ctype._fields_
    return _np.dtype({"names": [f[0] for f in fields], "formats": [_NP_OF[f[1]] for f in fields],
                      "offsets": [getattr(ctype, f[0]).offset for f in fields], "itemsize": ctypes.sizeof(ctype)})


def _as_dict(s):
    return {f[0]: getattr(s, f[0]) for f in s._fields_}


# ---- worlds ---------------------------------------------------------------------------------

class World:
    """A world in memory Python owns (aligned to dem_world_align()).

    World(capacities=None, **keys): keys of dem_params by their table names (dt, cn,
    ck, friction_law="rate_capped", box_right, seed, ...); capacities a dict or a
    dem_capacities (default: dem_default_capacities(max_discs=4096)).
    """

    def __init__(self, capacities=None, max_discs=4096, **keys):
        p = _definition(keys, 0)
        why = _abi.Refusal()
        _check("dem_params_check", lib.dem_params_check(ctypes.byref(p), ctypes.byref(why)), _refusal_of(why))
        if capacities is None:
            caps = lib.dem_default_capacities(max_discs)
        elif isinstance(capacities, dict):
            caps = _abi.Capacities(**capacities)
        else:
            caps = capacities
        self._alloc(caps)
        w = ctypes.c_void_p()
        _check("dem_world_init_caps", lib.dem_world_init_caps(self._mem, self._bytes, ctypes.byref(p),
                                                              ctypes.byref(caps), ctypes.byref(w)))
        self._w = w

    def _alloc(self, caps):
        self._bytes = lib.dem_world_bytes(ctypes.byref(caps))
        if self._bytes == 0:
            raise DemError("dem_world_bytes", 4)
        align = lib.dem_world_align()
        self._buf = ctypes.create_string_buffer(self._bytes + align)
        addr = ctypes.addressof(self._buf)
        self._mem = ctypes.c_void_p((addr + align - 1) // align * align)

    # -- construction
    @classmethod
    def from_snapshot(cls, snapshot):
        """A world from dem_snapshot_save's bytes, with the capacities it was saved with."""
        data = bytes(snapshot)
        caps = _abi.Capacities()
        _check("dem_snapshot_capacities", lib.dem_snapshot_capacities(data, len(data), ctypes.byref(caps), None))
        self = cls.__new__(cls)
        self._alloc(caps)
        w = ctypes.c_void_p()
        _check("dem_snapshot_load", lib.dem_snapshot_load(self._mem, self._bytes, data, len(data), ctypes.byref(w)))
        self._w = w
        return self

    def _last_refusal(self):
        r = _abi.Refusal()
        if lib.dem_last_refusal(self._w, ctypes.byref(r)) == 0:
            return _refusal_of(r)
        return None

    def _call(self, name, status):
        if status != 0:
            raise DemError(name, status, self._last_refusal())

    def add_disc(self, x, y, r=1.0, m=1.0, inertia=0.0, theta=0.0, vx=0.0, vy=0.0, omega=0.0):
        d = _abi.DiscDef(x, y, r, m, inertia, theta, vx, vy, omega)
        i = ctypes.c_uint32()
        self._call("dem_add_disc", lib.dem_add_disc(self._w, ctypes.byref(d), ctypes.byref(i)))
        return i.value

    def fill_rsa(self, r=1.0, m=1.0, inertia=0.0, max_failures=1000, max_discs=None, radii=None, density=0.0):
        """Random sequential addition in the current box; returns the discs added."""
        d = lib.dem_default_rsa_def()
        d.r, d.m, d.inertia, d.max_failures, d.density = r, m, inertia, max_failures, density
        if max_discs is not None:
            d.max_discs = max_discs
        table = None
        if radii is not None:
            table = (ctypes.c_double * len(radii))(*radii)
            d.radii = ctypes.cast(table, ctypes.POINTER(ctypes.c_double))
            d.n_radii = len(radii)
        added = ctypes.c_uint32()
        self._call("dem_fill_rsa", lib.dem_fill_rsa(self._w, ctypes.byref(d), ctypes.byref(added)))
        return added.value

    def protocol_start(self, **keys):
        """Consolidation, rest and shear: keys of dem_protocol_def by their table names
        (U, compact_speed, rest_max_time, target_width, drive="spring", ...)."""
        q = _definition(keys, 1)
        why = _abi.Refusal()
        _check("dem_protocol_check", lib.dem_protocol_check(ctypes.byref(q), ctypes.byref(why)), _refusal_of(why))
        self._call("dem_protocol_start", lib.dem_protocol_start(self._w, ctypes.byref(q)))

    def protocol_stop(self):
        self._call("dem_protocol_stop", lib.dem_protocol_stop(self._w))

    def step(self, n=1, joined=False):
        """n steps; raises DemError (the world halted or the step refused) with the steps
        done in .done. joined: dem_step_joined (the same bits, 4-7% faster up to 1e5
        discs and 12-17% at 1e6; its failures come one kick later, dem.h)."""
        done = ctypes.c_uint32()
        fn = "dem_step_joined" if joined else "dem_step"
        s = getattr(lib, fn)(self._w, n, ctypes.byref(done))
        if s != 0:
            e = DemError(fn, s, self._last_refusal())
            e.done = done.value
            raise e
        return done.value

    # -- reading
    @property
    def disc_count(self):
        return lib.dem_disc_count(self._w)

    @property
    def step_count(self):
        return lib.dem_world_step(self._w)

    @property
    def phase(self):
        return PHASES[lib.dem_world_phase(self._w)]

    @property
    def phase_start_step(self):
        return lib.dem_phase_start_step(self._w)

    def params(self):
        """The world's definition, key by key (the kernel's table names)."""
        p = _abi.Params()
        self._call("dem_world_get_params", lib.dem_world_get_params(self._w, ctypes.byref(p)))
        return {k: _get_key(p, i) for k, i in _INFO.items() if i["group"] == 0}

    def capacities(self):
        c = _abi.Capacities()
        self._call("dem_world_get_capacities", lib.dem_world_get_capacities(self._w, ctypes.byref(c)))
        return _as_dict(c)

    def stats(self):
        s = _abi.Stats()
        self._call("dem_get_stats", lib.dem_get_stats(self._w, ctypes.byref(s)))
        out = _as_dict(s)
        out["phase"] = PHASES[s.phase]
        return out

    def ledger(self):
        L = _abi.Ledger()
        self._call("dem_get_ledger", lib.dem_get_ledger(self._w, ctypes.byref(L)))
        return _as_dict(L)

    def drive(self):
        d = _abi.DriveState()
        self._call("dem_get_drive", lib.dem_get_drive(self._w, ctypes.byref(d)))
        return _as_dict(d)

    def halt(self):
        h = _abi.Halt()
        self._call("dem_get_halt", lib.dem_get_halt(self._w, ctypes.byref(h)))
        return _as_dict(h)

    def wall(self, k):
        """k: 0..3 or "left", "right", "bottom", "top"."""
        k = WALLS.index(k) if isinstance(k, str) else k
        s = _abi.WallState()
        self._call("dem_get_wall", lib.dem_get_wall(self._w, k, ctypes.byref(s)))
        return _as_dict(s)

    def box_stress(self):
        out = (ctypes.c_double * 4)()
        self._call("dem_get_box_stress", lib.dem_get_box_stress(self._w, out))
        return list(out)

    def discs(self):
        """Every disc (dem_disc_state): a numpy structured array (x, y, theta, vx, vy,
        omega, ax, ay, alpha, r, m, inertia), or a list of dicts without numpy."""
        n = self.disc_count
        rows = (_abi.DiscState * n)()
        for i in range(n):
            self._call("dem_get_disc", lib.dem_get_disc(self._w, i, ctypes.byref(rows[i])))
        return _array(rows, _abi.DiscState)

    def stresses(self):
        """Every disc's stress (dem_stress: s11, s12, s21, s22, p1, p2, dir_x, dir_y)."""
        n = self.disc_count
        rows = (_abi.Stress * n)()
        if n:
            self._call("dem_get_stresses", lib.dem_get_stresses(self._w, rows, n))
        return _array(rows, _abi.Stress)

    def contacts(self):
        """The contacts of the last force evaluation (dem_contact: kind 0 disc, 1 wall;
        i, j, cx, cy, nx, ny, overlap, fn, fs, sliding, dissipation)."""
        cur = _abi.ContactCursor()
        out = []
        while True:
            c = _abi.Contact()
            s = lib.dem_contact_next(self._w, ctypes.byref(cur), ctypes.byref(c))
            if s == 1:  # DEM_END
                break
            self._call("dem_contact_next", s)
            out.append(c)
        return _array((_abi.Contact * len(out))(*out), _abi.Contact)

    def reset_contact_dissipation(self):
        self._call("dem_reset_contact_dissipation", lib.dem_reset_contact_dissipation(self._w))

    def state_hash(self):
        h = ctypes.c_uint64()
        self._call("dem_state_hash", lib.dem_state_hash(self._w, ctypes.byref(h)))
        return h.value

    def snapshot(self):
        """dem_snapshot_save's bytes (World.from_snapshot loads them)."""
        n = ctypes.c_size_t()
        self._call("dem_snapshot_size", lib.dem_snapshot_size(self._w, ctypes.byref(n)))
        buf = ctypes.create_string_buffer(n.value)
        written = ctypes.c_size_t()
        self._call("dem_snapshot_save", lib.dem_snapshot_save(self._w, buf, n.value, ctypes.byref(written)))
        return buf.raw[:written.value]

    # -- experiments
    shear_time = None  # set by experiment(): the duration of the shear phase

    def run_to_end(self, shear_time=None, chunk=1000):
        """Steps until the shear phase has lasted shear_time (the experiment's by
        default), by demsim's rule: the run ends once (step - phase start) dt >= shear_time."""
        t = self.shear_time if shear_time is None else shear_time
        if t is None:
            raise ValueError("no shear_time: give one, or build the world with experiment()")
        dt = self.params()["dt"]
        while True:
            if self.phase != "shear":
                self.step(1)
                continue
            done = self.step_count - self.phase_start_step
            k = max(0, int(math.ceil(t / dt)) - done)
            while k > 0 and (done + k - 1) * dt >= t:
                k -= 1
            while (done + k) * dt < t:
                k += 1
            if k == 0:
                return self
            self.step(min(chunk, k))


def _experiment_dirs():
    here = os.path.dirname(os.path.abspath(__file__))
    dirs = [os.path.join(here, "experiments"), os.path.join(here, "..", "..", "port", "host", "experiments")]
    try:
        from . import _paths
        dirs.insert(0, _paths.EXPDIR)
    except ImportError:
        pass
    return [d for d in dirs if os.path.isdir(d)]


# demsim keys an experiment may hold that are not the kernel's, and what they mean here.
_DEMSIM_KEYS = {"box0", "box1", "radius", "mass", "inertia", "density", "rsa_failures", "shear_time", "radius_dist",
                "output_every", "stress_every", "contacts_every", "max_steps", "checkpoint_every", "on_deep_overlap"}


def read_experiment(ref):
    """The key=value lines of a named experiment (port/host/experiments/NAME.exp) or an
    .exp file, as a dict."""
    path = ref if (os.sep in ref or ref.endswith(".exp")) else None
    if path is None:
        for d in _experiment_dirs():
            candidate = os.path.join(d, ref + ".exp")
            if os.path.exists(candidate):
                path = candidate
                break
        if path is None:
            raise KeyError("no named experiment %r" % ref)
    keys = {}
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            text = line.split(" #", 1)[0].strip() if not line.lstrip().startswith("#") else ""
            if not text:
                continue
            if "=" not in text:
                raise ValueError("%s:%d: expected key=value" % (path, n))
            k, v = (s.strip() for s in text.split("=", 1))
            keys[k] = v
    return keys


def _value(key, text):
    info = _INFO.get(key)
    if info and info["type"] == _abi.PARAM_ENUM:
        return text if not text.lstrip("-").isdigit() else int(text)
    if info and info["type"] in (_abi.PARAM_INT, _abi.PARAM_U64):
        return int(text)
    try:
        return float(text)
    except ValueError:
        return text


def experiment(ref, **overrides):
    """A world built as `demsim run exp=REF key=value ...` builds it: the kernel keys
    of the experiment (and overrides), the box from box0 and box1, random sequential
    addition of one radius, the protocol started; its shear_time kept for run_to_end().
    Its state hash at every step equals demsim's. Radius distributions (radius_dist
    other than mono) are demsim's alone: use demsim for them."""
    keys = read_experiment(ref)
    keys.update({k: str(v) for k, v in overrides.items()})
    if keys.get("radius_dist", "mono") != "mono":
        raise NotImplementedError("radius_dist=%s: the radius tables are demsim's (use demsim run)" % keys["radius_dist"])
    unknown = [k for k in keys if k not in _INFO and k not in _DEMSIM_KEYS]
    if unknown:
        raise KeyError("unknown keys %s" % ", ".join(sorted(unknown)))
    kernel = {k: _value(k, v) for k, v in keys.items() if k in _INFO}
    params = {k: v for k, v in kernel.items() if _INFO[k]["group"] == 0}
    protocol = {k: v for k, v in kernel.items() if _INFO[k]["group"] == 1}
    # demsim resolves every follower (the walls carry their own, equal, material).
    params.setdefault("wall_follows_disc", 0)
    for k, info in _INFO.items():
        if info["group"] == 0 and info["follows"] and k not in params:
            params[k] = params.get(info["follows"], _get_key(lib.dem_default_params(), _INFO[info["follows"]]))
    box0, box1 = float(keys.get("box0", 20)), float(keys.get("box1", 14))
    periodic = int(params.get("periodic_x", 0)) != 0
    params.update(box_left=0.0, box_bottom=0.0, box_right=box1 if periodic else box0,
                  box_top=box0 * box0 / box1 if periodic else box0)
    r = float(keys.get("radius", 1.0))
    # demsim's capacities: the most discs RSA can place (a hexagonal packing), never < 16.
    discs = max(16, int(box0 * box0 / (2.0 * math.sqrt(3.0) * r * r) + 16.0))
    w = World(max_discs=discs, **params)
    w.fill_rsa(r=r, m=float(keys.get("mass", 1.0)), inertia=float(keys.get("inertia", 0.0)),
               max_failures=int(keys.get("rsa_failures", 1000)), density=float(keys.get("density", 0.0)))
    protocol.update(target_width=box1, target_height=box1)
    w.protocol_start(**protocol)
    w.shear_time = float(keys.get("shear_time", 3.0))
    return w
