// SPDX-License-Identifier: Apache-2.0
// The RawSlf cache: an explicit hash of the bake's inputs (XXH3-128, Collet's xxHash) and a
// small checksummed file per entry (layout in raw_slf_cache.h).
#include "slf/cook/bake/raw_slf_cache.h"
#include "slf/cook/common/cache_folder.h"

#include <array>
#include <bit>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <new>
#include <span>
#include <stdexcept>
#include <system_error>
#include <vector>

#define XXH_STATIC_LINKING_ONLY // XXH3_state_t on the stack (as slf_format.cpp)
#include <xxhash.h>

#include "slf/cook/write/staged_file.h"

namespace slf::cook {
namespace {

static_assert(std::endian::native == std::endian::little, "the cache file is little-endian and written natively");

constexpr std::array<char, 8> kMagic{'S', 'L', 'F', 'R', 'A', 'W', 'C', '\0'};
constexpr std::size_t kHeaderSize = 40;
constexpr std::uint32_t kMaxName = 4096;
constexpr std::uint32_t kMaxSide = 4096;

// Feeds values into an XXH3-128 state one field at a time, each with a fixed width, and
// variable-length data with its length first, so that different inputs cannot serialise to
// the same bytes.
class Hasher {
public:
  Hasher() : state_(XXH3_createState()) {
    if (state_ == nullptr) throw std::bad_alloc();
    XXH3_128bits_reset(state_);
  }
  ~Hasher() { XXH3_freeState(state_); }
  Hasher(const Hasher&) = delete;
  Hasher& operator=(const Hasher&) = delete;

  void bytes(const void* data, std::size_t size) { XXH3_128bits_update(state_, data, size); }
  void u64(std::uint64_t v) { bytes(&v, sizeof v); }
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  void f32(float v) { u64(std::bit_cast<std::uint32_t>(v)); }
  void b(bool v) { u64(v ? 1u : 0u); }
  void str(const std::string& s) {
    u64(s.size());
    bytes(s.data(), s.size());
  }
  void v2(glm::vec2 v) {
    f32(v.x);
    f32(v.y);
  }
  void v3(glm::vec3 v) {
    v2({v.x, v.y});
    f32(v.z);
  }
  void v4(glm::vec4 v) {
    v3({v.x, v.y, v.z});
    f32(v.w);
  }
  template <class T, class F> void list(const std::vector<T>& xs, F each) {
    u64(xs.size());
    for (const T& x : xs) each(x);
  }

  RawSlfCacheKey digest() const {
    const XXH128_hash_t h = XXH3_128bits_digest(state_);
    return {h.high64, h.low64};
  }

private:
  XXH3_state_t* state_;
};

void hash_texture(Hasher& h, const TextureRef& t) {
  h.i64(t.image), h.i64(t.texcoord), h.b(t.srgb), h.i64(static_cast<int>(t.wrap_s)), h.i64(static_cast<int>(t.wrap_t)),
      h.b(t.nearest);
}

void hash_material(Hasher& h, const Material& m) {
  h.str(m.name);
  h.v4(m.base_color_factor), hash_texture(h, m.base_color_texture);
  h.f32(m.metallic_factor), h.f32(m.roughness_factor), hash_texture(h, m.metallic_roughness_texture);
  hash_texture(h, m.normal_texture), h.f32(m.normal_scale);
  h.v3(m.emissive_factor), hash_texture(h, m.emissive_texture), h.f32(m.emissive_strength);
  h.f32(m.ior), h.f32(m.specular_factor), hash_texture(h, m.specular_texture);
  h.v3(m.specular_color_factor), hash_texture(h, m.specular_color_texture);
  h.b(m.conductor.has_value());
  if (m.conductor) h.str(m.conductor->preset), h.v3(m.conductor->eta), h.v3(m.conductor->k);
  h.b(m.perfect_specular), h.i64(static_cast<int>(m.alpha_mode)), h.f32(m.alpha_cutoff), h.b(m.double_sided);
}

void hash_primitive(Hasher& h, const Primitive& p) {
  h.list(p.positions, [&](glm::vec3 v) { h.v3(v); });
  h.list(p.normals, [&](glm::vec3 v) { h.v3(v); });
  h.list(p.tangents, [&](glm::vec4 v) { h.v4(v); });
  h.list(p.texcoord0, [&](glm::vec2 v) { h.v2(v); });
  h.list(p.texcoord1, [&](glm::vec2 v) { h.v2(v); });
  h.list(p.colors, [&](glm::vec4 v) { h.v4(v); });
  h.list(p.indices, [&](std::uint32_t i) { h.u64(i); });
  h.i64(p.material), h.b(p.area_light);
}

void hash_scene(Hasher& h, const Scene& s) {
  h.list(s.meshes, [&](const Mesh& m) {
    h.str(m.name);
    h.list(m.primitives, [&](const Primitive& p) { hash_primitive(h, p); });
  });
  h.list(s.materials, [&](const Material& m) { hash_material(h, m); });
  h.list(s.images, [&](const Image& img) {
    h.i64(img.width), h.i64(img.height);
    h.u64(img.rgba.size());
    h.bytes(img.rgba.data(), img.rgba.size());
  });
  h.list(s.lights, [&](const PunctualLight& l) {
    h.i64(static_cast<int>(l.type)), h.v3(l.color), h.f32(l.intensity), h.f32(l.range), h.v3(l.position),
        h.v3(l.direction), h.f32(l.inner_cone_angle), h.f32(l.outer_cone_angle), h.f32(l.radius);
  });
  h.list(s.area_lights, [&](const AreaLight& a) { h.i64(a.mesh), h.i64(a.primitive), h.v3(a.emission), h.f32(a.area); });
  const Environment& e = s.environment;
  h.i64(static_cast<int>(e.kind)), h.v3(e.color), h.i64(e.width), h.i64(e.height);
  h.list(e.rgb, [&](float v) { h.f32(v); });
}

void hash_samples(Hasher& h, const ObjectSamples& o) {
  h.str(o.name), h.i64(o.mesh), h.i64(static_cast<int>(o.kind)), h.i64(o.width), h.i64(o.height), h.i64(o.uv_set);
  h.list(o.points, [&](const SamplePoint& p) { h.i64(p.primitive), h.u64(p.triangle), h.v2(p.barycentric); });
  h.list(o.lookup, [&](std::int32_t i) { h.i64(i); });
}

// Revision of the estimators' results, hashed with the parameters: bumped whenever the values
// a bake produces change for the same inputs (2: spherical lights cast shadows; the shared-
// incident estimator pools the guided samples of all directions; 3: the shared-incident GGX
// sums run on four float lanes, which rounds differently; 4: the BSDF's GGX terms and VNDF
// sampling in float, trace/ggx_float.h; 5: generated tangents come from the primitive's local
// space, docs/import.md). It works alongside kRawSlfCacheVersion, which versions the file layout.
constexpr std::int64_t kBakeRevision = 5;

void hash_params(Hasher& h, const BakeParams& p) {
  h.i64(kBakeRevision);
  h.i64(p.m1), h.i64(p.m2), h.i64(p.cell_strata), h.i64(static_cast<int>(p.mode)), h.i64(p.direction_paths),
      h.i64(p.incident_samples), h.f32(p.light_fraction), h.i64(p.guided_samples), h.i64(p.max_bounces), h.u64(p.seed);
}

template <class T> void put(std::vector<unsigned char>& out, T v) {
  const auto* b = reinterpret_cast<const unsigned char*>(&v);
  out.insert(out.end(), b, b + sizeof v);
}

template <class T> T get(const std::vector<unsigned char>& in, std::size_t at) {
  T v;
  std::memcpy(&v, in.data() + at, sizeof v);
  return v;
}

} // namespace

std::string RawSlfCacheKey::hex() const {
  char buf[33];
  std::snprintf(buf, sizeof buf, "%016llx%016llx", static_cast<unsigned long long>(high),
                static_cast<unsigned long long>(low));
  return buf;
}

RawSlfCacheKey raw_slf_cache_key(const Scene& scene, const ObjectSamples& samples, const BakeParams& params) {
  Hasher h;
  h.str("slfkit RawSlf cache");
  h.u64(kRawSlfCacheVersion);
  hash_scene(h, scene);
  hash_samples(h, samples);
  hash_params(h, params);
  return h.digest();
}

std::filesystem::path raw_slf_cache_path(const std::filesystem::path& dir, const RawSlfCacheKey& key) {
  return dir / (key.hex() + ".rawslf");
}

void store_raw_slf(const std::filesystem::path& dir, const RawSlfCacheKey& key, const RawSlf& slf) {
  const std::size_t values = slf.n * static_cast<std::size_t>(slf.m1) * static_cast<std::size_t>(slf.m2);
  for (const HrdfPlane& p : slf.planes)
    if (p.values.size() != values)
      throw std::invalid_argument("store_raw_slf: '" + slf.name + "': a plane does not hold n * m1 * m2 values");
  if (slf.name.size() > kMaxName) throw std::invalid_argument("store_raw_slf: name longer than 4096 bytes");

  // The header and name are assembled here; the planes go from the RawSlf to the file, hashed
  // as they go (a copy of the whole entry would double a large object's memory: docs/cook.md,
  // "Memory").
  std::vector<unsigned char> out;
  out.reserve(kHeaderSize + slf.name.size());
  out.insert(out.end(), kMagic.begin(), kMagic.end());
  put(out, kRawSlfCacheVersion);
  put(out, static_cast<std::uint32_t>(slf.m1));
  put(out, static_cast<std::uint32_t>(slf.m2));
  put(out, static_cast<std::uint32_t>(slf.name.size()));
  put(out, static_cast<std::uint64_t>(slf.n));
  put(out, slf.peak);
  put(out, std::uint32_t{0});
  out.insert(out.end(), slf.name.begin(), slf.name.end());

  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  // Staged like every output (unique temporary, fsync, rename): concurrent cooks of the same
  // object never see a half entry, and the last complete one wins.
  const std::filesystem::path target = raw_slf_cache_path(dir, key);
  try {
    write_file_atomically(target, [&](const std::filesystem::path& temporary) {
      XXH3_state_t state;
      XXH3_64bits_reset(&state);
      std::ofstream file(temporary, std::ios::binary);
      const auto write = [&](const void* data, std::size_t bytes) {
        XXH3_64bits_update(&state, data, bytes);
        file.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
      };
      write(out.data(), out.size());
      for (const HrdfPlane& p : slf.planes) write(p.values.data(), p.values.size() * sizeof(float));
      const std::uint64_t sum = XXH3_64bits_digest(&state);
      file.write(reinterpret_cast<const char*>(&sum), sizeof sum);
      file.close();
      if (!file) throw std::runtime_error(target.string() + ": cannot write the entry (disk full?)");
    });
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("store_raw_slf: ") + e.what());
  }
}

RawSlfCacheLoad load_raw_slf(const std::filesystem::path& dir, const RawSlfCacheKey& key) {
  const std::filesystem::path path = raw_slf_cache_path(dir, key);
  RawSlfCacheLoad load = load_raw_slf_file(path);
  if (load.slf) mark_cache_entry_used(path); // a hit: pruning keeps it longest
  return load;
}

RawSlfCacheLoad load_raw_slf_file(const std::filesystem::path& path) {
  const auto miss = [&](const std::string& why) { return RawSlfCacheLoad{std::nullopt, path.string() + ": " + why}; };
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return miss("no entry");
  if (size < kHeaderSize + 8) return miss("truncated (" + std::to_string(size) + " bytes, shorter than a header)");

  std::ifstream f(path, std::ios::binary);
  std::vector<unsigned char> in(kHeaderSize);
  if (!f.read(reinterpret_cast<char*>(in.data()), static_cast<std::streamsize>(kHeaderSize)))
    return miss("cannot read the header");
  if (std::memcmp(in.data(), kMagic.data(), kMagic.size()) != 0) return miss("bad magic");
  const auto version = get<std::uint32_t>(in, 8), m1 = get<std::uint32_t>(in, 12), m2 = get<std::uint32_t>(in, 16),
             name_len = get<std::uint32_t>(in, 20);
  const auto n = get<std::uint64_t>(in, 24);
  if (version != kRawSlfCacheVersion) return miss("version " + std::to_string(version) + ", expected " +
                                                   std::to_string(kRawSlfCacheVersion));
  if (m1 < 1 || m2 < 1 || m1 > kMaxSide || m2 > kMaxSide) return miss("bad m1 x m2");
  if (name_len > kMaxName) return miss("name too long");
  // Compare against the file size before multiplying out n, so no count can overflow.
  const std::uintmax_t per_hrdf = 3ull * m1 * m2 * sizeof(float);
  const std::uintmax_t fixed = kHeaderSize + name_len + 8;
  if (size < fixed || (size - fixed) % per_hrdf != 0 || (size - fixed) / per_hrdf != n)
    return miss("size " + std::to_string(size) + " does not match the header (truncated or oversized)");

  // The planes are read straight into the RawSlf and hashed as they come (no copy of the whole
  // entry: docs/cook.md, "Memory").
  in.resize(kHeaderSize + name_len);
  if (!f.read(reinterpret_cast<char*>(in.data() + kHeaderSize), static_cast<std::streamsize>(name_len)))
    return miss("cannot read the name");
  XXH3_state_t state;
  XXH3_64bits_reset(&state);
  XXH3_64bits_update(&state, in.data(), in.size());
  RawSlf slf = make_raw_slf(static_cast<std::size_t>(n), static_cast<int>(m1), static_cast<int>(m2));
  slf.name.assign(reinterpret_cast<const char*>(in.data() + kHeaderSize), name_len);
  slf.peak = get<float>(in, 32);
  for (HrdfPlane& p : slf.planes) {
    const std::size_t bytes = p.values.size() * sizeof(float);
    if (!f.read(reinterpret_cast<char*>(p.values.data()), static_cast<std::streamsize>(bytes))) return miss("cannot read the data");
    XXH3_64bits_update(&state, p.values.data(), bytes);
  }
  std::uint64_t sum = 0;
  if (!f.read(reinterpret_cast<char*>(&sum), sizeof sum)) return miss("cannot read the checksum");
  if (sum != XXH3_64bits_digest(&state)) return miss("checksum mismatch (corrupt)");
  return {std::move(slf), {}};
}

} // namespace slf::cook
