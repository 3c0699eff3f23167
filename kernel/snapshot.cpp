// snapshot.cpp - the state hash and snapshots, both walking visit_state (state.h).
//
// Snapshot layout, every number little-endian whatever the host:
//   0   "DEMSNAP1"            8 bytes
//   8   version (1)           u32
//   12  number type           u32 (dem_number)
//   16  payload length L      u64
//   24  payload               L bytes: the fields of visit_state in order (first the
//                             saving world's capacities and the state's disc and pair
//                             counts, visit_caps); reals as
//                             their 64-bit patterns, u8/u32/i32/u64 at their widths
//   24+L checksum             u64: state_hash64 of bytes [0, 24+L)
// GCC 12 at -O3 with an AVX-512 target (-march=znver3/native) spends over 30 minutes
// and 5 GB vectorizing this file's byte loops; serialisation gains nothing from it.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("no-tree-loop-vectorize")
#endif

#include "snapshot.h"

#include "state.h"

namespace dem {

namespace {

constexpr uint8_t kMagic[8] = {'D', 'E', 'M', 'S', 'N', 'A', 'P', '1'};
// 2: the capacities and counts ahead, the extension blocks (friction laws, wall material,
// vector level; the drives), where the halt happened.
constexpr uint32_t kVersion = 2;
constexpr uint64_t kHeader = kSnapshotPayloadStart, kTrailer = kSnapshotTrailerBytes;

inline uint64_t rotl(uint64_t v, int k) { return (v << k) | (v >> (64 - k)); }

// Word-wise hash: integer operations only, so the same on every platform.
struct Hash64 {
  uint64_t h = 0x243F6A8885A308D3ull;
  uint64_t words = 0;
  void word(uint64_t v) {
    h = rotl(h ^ (v * 0x9E3779B97F4A7C15ull), 29) * 0xBF58476D1CE4E5B9ull;
    ++words;
  }
  uint64_t final() const {
    uint64_t z = h ^ words;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
};

template <class R>
inline uint64_t real_bits(R v) {
  static_assert(sizeof(R) == 8, "reals are 64-bit");
  return __builtin_bit_cast(uint64_t, v);  // double: IEEE pattern; Fixed: its raw int64
}

inline uint64_t f64_bits(double v) { return real_bits(v); }

// The visitors that only read the world: a loader's checks are nothing to them.
struct NoChecks {
  void local(bool) {}
  void check(bool) {}
};

template <class R>
struct HashVisitor : NoChecks {
  static constexpr bool kLoads = false;
  static constexpr bool kHashOnly = true;
  bool store() const { return false; }
  bool ok() const { return true; }
  Hash64 h;
  void u64(uint64_t& v) { h.word(v); }
  void u32(uint32_t& v) { h.word(v); }
  void u8(uint8_t& v) { h.word(v); }
  void i32(int32_t& v) { h.word(static_cast<uint32_t>(v)); }
  void f64(double& v) { h.word(f64_bits(v)); }
  void real(R& v) { h.word(real_bits(v)); }
  void measure(R&) {}
  void cache_param(double&) {}
  void cache_i32(int32_t&) {}
  void count(uint32_t& n, int) { h.word(n); }
  void cache_u32(uint32_t&) {}
  void contact(uint32_t& i, uint32_t& j, uint32_t) {
    h.word(i);
    h.word(j);
  }
};

template <class R>
struct SizeVisitor : NoChecks {
  static constexpr bool kLoads = false;
  static constexpr bool kHashOnly = false;
  bool store() const { return false; }
  bool ok() const { return true; }
  uint64_t bytes = 0;
  void u64(uint64_t&) { bytes += 8; }
  void u32(uint32_t&) { bytes += 4; }
  void u8(uint8_t&) { bytes += 1; }
  void i32(int32_t&) { bytes += 4; }
  void f64(double&) { bytes += 8; }
  void real(R&) { bytes += 8; }
  void measure(R&) { bytes += 8; }
  void cache_param(double&) { bytes += 8; }
  void cache_i32(int32_t&) { bytes += 4; }
  void count(uint32_t&, int) { bytes += 4; }
  void cache_u32(uint32_t&) { bytes += 4; }
  void contact(uint32_t&, uint32_t&, uint32_t) { bytes += 8; }
};

inline void put_le(uint8_t* p, uint64_t v, int nbytes) {
  for (int k = 0; k < nbytes; ++k) p[k] = static_cast<uint8_t>(v >> (8 * k));
}
inline uint64_t get_le(const uint8_t* p, int nbytes) {
  uint64_t v = 0;
  for (int k = 0; k < nbytes; ++k) v |= static_cast<uint64_t>(p[k]) << (8 * k);
  return v;
}

template <class R>
struct WriteVisitor : NoChecks {
  static constexpr bool kLoads = false;
  static constexpr bool kHashOnly = false;
  bool store() const { return false; }
  bool ok() const { return true; }
  uint8_t* p;
  void put(uint64_t v, int nb) {
    put_le(p, v, nb);
    p += nb;
  }
  void u64(uint64_t& v) { put(v, 8); }
  void u32(uint32_t& v) { put(v, 4); }
  void u8(uint8_t& v) { put(v, 1); }
  void i32(int32_t& v) { put(static_cast<uint32_t>(v), 4); }
  void f64(double& v) { put(f64_bits(v), 8); }
  void real(R& v) { put(real_bits(v), 8); }
  void measure(R& v) { put(real_bits(v), 8); }
  void cache_param(double& v) { put(f64_bits(v), 8); }
  void cache_i32(int32_t& v) { put(static_cast<uint32_t>(v), 4); }
  void count(uint32_t& n, int) { put(n, 4); }
  void cache_u32(uint32_t& v) { put(v, 4); }
  void contact(uint32_t& i, uint32_t& j, uint32_t) {
    put(i, 4);
    put(j, 4);
  }
};

// Reads a payload; with store == false it only checks it (writing nothing anywhere).
template <class R>
struct ReadVisitor {
  static constexpr bool kLoads = true;
  static constexpr bool kHashOnly = false;
  const uint8_t* p;
  const uint8_t* end;
  bool storing;
  dem_status status = DEM_OK;
  uint32_t last_i = 0, last_j = 0;
  bool any_contact = false;
  bool locals = false;  // values go to the caller's locals (keep_value), stored or not
  bool store() const { return storing; }
  bool ok() const { return status == DEM_OK; }
  void fail(dem_status s) {
    if (status == DEM_OK) status = s;  // the first error wins
  }
  void local(bool on) { locals = on; }
  // A value read into a local that is not what a world can hold: checksummed, but not
  // a state any world reaches (a crafted or buggy writer).
  void check(bool valid) {
    if (!valid) fail(DEM_ERR_CORRUPT);
  }
  uint64_t get(int nb) {
    if (end - p < nb) {
      fail(DEM_ERR_CORRUPT);
      return 0;
    }
    const uint64_t v = get_le(p, nb);
    p += nb;
    return v;
  }
  template <class T>
  void set(T& field, T v) {
    if ((storing || locals) && ok()) field = v;
  }
  void u64(uint64_t& v) { set(v, get(8)); }
  void u32(uint32_t& v) { set(v, static_cast<uint32_t>(get(4))); }
  void u8(uint8_t& v) { set(v, static_cast<uint8_t>(get(1))); }
  void i32(int32_t& v) {  // the caller's local: always written, it is not world memory
    v = static_cast<int32_t>(static_cast<uint32_t>(get(4)));
  }
  R real_of(uint64_t bits) {
    const R v = __builtin_bit_cast(R, bits);
    if (!is_finite(Num<R>::to_double(v))) fail(DEM_ERR_CORRUPT);
    return v;
  }
  void f64(double& v) {
    double x;
    const uint64_t bits = get(8);
    __builtin_memcpy(&x, &bits, 8);
    if (!is_finite(x)) fail(DEM_ERR_CORRUPT);
    set(v, x);
  }
  void real(R& v) { set(v, real_of(get(8))); }
  void measure(R& v) { set(v, real_of(get(8))); }
  void cache_param(double& v) { f64(v); }
  void cache_i32(int32_t& v) { i32(v); }
  // The capacities of the target and the counts the payload announced at its start.
  uint32_t cap[2] = {0xffffffffu, 0xffffffffu};
  uint32_t ahead[5] = {0, 0, 0, 0, 0};
  int n_ahead = 0;
  void cache_u32(uint32_t& v) {  // the caller's local
    v = static_cast<uint32_t>(get(4));
    if (n_ahead < 5) ahead[n_ahead++] = v;
  }
  void count(uint32_t& n, int what) {  // n is the caller's local
    n = static_cast<uint32_t>(get(4));
    if (n_ahead == 5 && n != ahead[3 + what]) fail(DEM_ERR_CORRUPT);  // not the count announced
    if (n > cap[what]) fail(DEM_ERR_CAPACITY);
  }
  void contact(uint32_t& i, uint32_t& j, uint32_t n) {
    const uint32_t a = static_cast<uint32_t>(get(4)), b = static_cast<uint32_t>(get(4));
    if (!(a < b && b < n)) fail(DEM_ERR_CORRUPT);
    if (any_contact && !(a > last_i || (a == last_i && b > last_j))) fail(DEM_ERR_CORRUPT);
    any_contact = true;
    last_i = a;
    last_j = b;
    set(i, a);
    set(j, b);
  }
};

uint64_t bytes_hash(const uint8_t* p, uint64_t n) {
  Hash64 h;
  uint64_t k = 0;
  for (; k + 8 <= n; k += 8) h.word(get_le(p + k, 8));
  if (k < n) h.word(get_le(p + k, static_cast<int>(n - k)) | (uint64_t{1} << 63));
  return h.final();
}

}  // namespace

void snapshot_put_header(uint8_t* out, uint32_t number, uint64_t payload_bytes) {
  for (int k = 0; k < 8; ++k) out[k] = kMagic[k];
  put_le(out + 8, kVersion, 4);
  put_le(out + 12, number, 4);
  put_le(out + 16, payload_bytes, 8);
}

void snapshot_seal(uint8_t* snap, uint64_t len) {
  if (len >= kHeader + kTrailer) put_le(snap + len - kTrailer, bytes_hash(snap, len - kTrailer), 8);
}

template <class R>
uint64_t state_hash(const World<R>& w) {
  HashVisitor<R> v;
  visit_state(const_cast<World<R>&>(w), v);  // a non-loading visitor only reads
  return v.h.final();
}

template <class R>
uint64_t snapshot_size(const World<R>& w) {
  SizeVisitor<R> v;
  visit_state(const_cast<World<R>&>(w), v);
  return kHeader + v.bytes + kTrailer;
}

template <class R>
void snapshot_write(const World<R>& w, uint8_t* out, uint64_t total) {
  snapshot_put_header(out, static_cast<uint32_t>(w.number), total - kHeader - kTrailer);
  WriteVisitor<R> v{{}, out + kHeader};
  visit_state(const_cast<World<R>&>(w), v);
  put_le(out + total - kTrailer, bytes_hash(out, total - kTrailer), 8);
}

dem_status snapshot_header(const uint8_t* in, uint64_t len) {
  if (len < kHeader + kTrailer) return DEM_ERR_CORRUPT;
  for (int k = 0; k < 8; ++k)
    if (in[k] != kMagic[k]) return DEM_ERR_CORRUPT;
  if (get_le(in + 8, 4) != kVersion) return DEM_ERR_VERSION;
  const uint64_t number = get_le(in + 12, 4);
  if (number != DEM_NUMBER_DOUBLE && number != DEM_NUMBER_FIXED) return DEM_ERR_VERSION;
  if (get_le(in + 16, 8) != len - kHeader - kTrailer) return DEM_ERR_CORRUPT;  // truncated or padded
  if (get_le(in + len - kTrailer, 8) != bytes_hash(in, len - kTrailer)) return DEM_ERR_CORRUPT;
  return DEM_OK;
}

uint32_t snapshot_number(const uint8_t* in) { return static_cast<uint32_t>(get_le(in + 12, 4)); }

dem_status snapshot_params(const uint8_t* in, uint64_t len, dem_params* out) {
  ReadVisitor<double> v{in + kHeader, in + len - kTrailer, true};
  uint32_t c;
  for (int k = 0; k < 5; ++k) v.cache_u32(c);
  visit_params(*out, v);  // out is the caller's local
  return v.status;
}

template <class R>
dem_status snapshot_caps_of(const uint8_t* in, uint64_t len, SnapshotCaps* out) {
  ReadVisitor<R> v{in + kHeader, in + len - kTrailer, false};
  uint32_t c[5];
  for (uint32_t& x : c) v.cache_u32(x);
  if (v.status != DEM_OK) return v.status;
  if (c[0] < 1 || c[0] > kCapLimit || c[1] < 1 || c[1] > kCapLimit || c[2] < 1 || c[2] > kCapLimit || c[3] > c[0] ||
      c[4] > c[1])
    return DEM_ERR_CORRUPT;
  out->saved = Caps{c[0], c[1], c[2]};
  out->needed = Caps{c[3] > 0 ? c[3] : 1, c[4] > 0 ? c[4] : 1, 1};
  return DEM_OK;
}

template <class R>
dem_status snapshot_read(World<R>& w, const uint8_t* in, uint64_t len, bool store) {
  ReadVisitor<R> v{in + kHeader, in + len - kTrailer, store};
  v.cap[0] = w.cap.discs;
  v.cap[1] = w.cap.pairs;
  visit_state(w, v);
  if (v.status == DEM_OK && v.p != v.end) return DEM_ERR_CORRUPT;  // bytes left over
  return v.status;
}

template uint64_t state_hash<double>(const World<double>&);
template uint64_t snapshot_size<double>(const World<double>&);
template void snapshot_write<double>(const World<double>&, uint8_t*, uint64_t);
template dem_status snapshot_read<double>(World<double>&, const uint8_t*, uint64_t, bool);
template uint64_t state_hash<Fixed>(const World<Fixed>&);
template uint64_t snapshot_size<Fixed>(const World<Fixed>&);
template void snapshot_write<Fixed>(const World<Fixed>&, uint8_t*, uint64_t);
template dem_status snapshot_read<Fixed>(World<Fixed>&, const uint8_t*, uint64_t, bool);
template dem_status snapshot_caps_of<double>(const uint8_t*, uint64_t, SnapshotCaps*);
template dem_status snapshot_caps_of<Fixed>(const uint8_t*, uint64_t, SnapshotCaps*);

}  // namespace dem
