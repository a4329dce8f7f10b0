// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/cook/cook_config.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "slf/cook/encode/codec_registry.h"

namespace slf::cook {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

inline constexpr std::uintmax_t kMaxConfigBytes = 1u << 20;

// Reads one config object, key by key, knowing its path for messages; every key it does not
// consume is reported as unknown.
class Reader {
public:
  Reader(const json& object, std::string path, const fs::path& file) : object_(object), path_(std::move(path)), file_(file) {
    if (!object_.is_object()) fail(path_, "must be a JSON object");
  }

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw CookError(CookErrorKind::invalid_arguments, file_.string(), where.empty() ? "(top level)" : where, what);
  }
  std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  const json* find(const std::string& key) {
    seen_.push_back(key);
    const auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
  }

  // An integer that fits T (the value's meaning is check_cook_values's to judge).
  template <class T>
  std::optional<T> integer(const std::string& key) {
    const json* v = find(key);
    if (!v) return std::nullopt;
    constexpr long long hi = std::numeric_limits<T>::max() > static_cast<unsigned long long>(std::numeric_limits<long long>::max())
                                 ? std::numeric_limits<long long>::max()
                                 : static_cast<long long>(std::numeric_limits<T>::max());
    return integer_value<T>(*v, key_path(key), static_cast<long long>(std::numeric_limits<T>::min()), hi);
  }
  template <class T>
  T integer_value(const json& v, const std::string& where, long long lo, long long hi) const {
    if (!v.is_number_integer() && !v.is_number_unsigned()) fail(where, fmt::format("must be an integer, not {}", v.dump()));
    // Compare in the widest type: a huge unsigned must not wrap into range.
    if (v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(hi))
      fail(where, fmt::format("{} is out of range [{}, {}]", v.dump(), lo, hi));
    const long long x = v.get<long long>();
    if (x < lo || x > hi) fail(where, fmt::format("{} is out of range [{}, {}]", x, lo, hi));
    return static_cast<T>(x);
  }
  std::optional<double> number(const std::string& key) {
    const json* v = find(key);
    if (!v) return std::nullopt;
    if (!v->is_number()) fail(key_path(key), fmt::format("must be a number, not {}", v->dump()));
    return v->get<double>();
  }
  std::optional<bool> boolean(const std::string& key) {
    const json* v = find(key);
    if (!v) return std::nullopt;
    if (!v->is_boolean()) fail(key_path(key), fmt::format("must be true or false, not {}", v->dump()));
    return v->get<bool>();
  }
  std::optional<std::string> string(const std::string& key) {
    const json* v = find(key);
    if (!v) return std::nullopt;
    if (!v->is_string()) fail(key_path(key), fmt::format("must be a string, not {}", v->dump()));
    return v->get<std::string>();
  }
  std::optional<fs::path> path(const std::string& key) {
    const auto s = string(key);
    if (!s) return std::nullopt;
    if (s->empty()) fail(key_path(key), "must not be empty");
    const fs::path p(*s);
    return p.is_absolute() ? p : file_.parent_path() / p;
  }
  // t per plane: [tY, tCb, tCr], or one number for all three.
  std::optional<std::array<std::uint32_t, 3>> sparsity(const std::string& key) {
    const json* v = find(key);
    if (!v) return std::nullopt;
    std::array<std::uint32_t, 3> t{};
    if (v->is_array()) {
      if (v->size() != 3) fail(key_path(key), fmt::format("needs 3 values (Y, Cb, Cr), has {}", v->size()));
      for (std::size_t p = 0; p < 3; ++p)
        t[p] = integer_value<std::uint32_t>((*v)[p], fmt::format("{}[{}]", key_path(key), p), 0, UINT32_MAX);
    } else {
      t.fill(integer_value<std::uint32_t>(*v, key_path(key), 0, UINT32_MAX));
    }
    return t;
  }

  // After every known key was read: anything else is a typo the user wants to hear about.
  void reject_unknown() const {
    for (const auto& [key, value] : object_.items())
      if (std::find(seen_.begin(), seen_.end(), key) == seen_.end()) {
        std::string known;
        for (const std::string& k : seen_) known += (known.empty() ? "" : ", ") + k;
        fail(key_path(key), fmt::format("unknown key (known here: {})", known));
      }
  }

private:
  const json& object_;
  std::string path_;
  const fs::path& file_;
  std::vector<std::string> seen_;
};

// "target_psnr" (dB) or "budget" (bytes): one of them, or neither.
std::optional<QualityTarget> read_target(Reader& r, const std::string& scope) {
  const std::optional<double> psnr = r.number("target_psnr");
  const std::optional<std::uint64_t> budget = r.integer<std::uint64_t>("budget");
  if (psnr && budget)
    r.fail(scope + "budget", "cannot be given with target_psnr: a target is a PSNR or a byte budget, not both");
  if (psnr) return QualityTarget{QualityTarget::Kind::psnr, *psnr};
  if (budget) return QualityTarget{QualityTarget::Kind::bytes, static_cast<double>(*budget)};
  return std::nullopt;
}

ObjectOverrides read_object(Reader& r, const std::string& scope) {
  ObjectOverrides o;
  o.resolution = r.integer<int>("resolution");
  o.spp = r.integer<int>("spp");
  o.clusters = r.integer<std::size_t>("clusters");
  o.exemplars = r.integer<std::uint32_t>("exemplars");
  o.sparsity = r.sparsity("sparsity");
  o.epsilon = r.number("error");
  o.train_fraction = r.number("train_fraction");
  o.chroma_subsample = r.boolean("chroma_subsample");
  if (const auto name = r.string("method")) {
    const Codec* c = find_codec(*name);
    if (!c) r.fail(scope + "method", fmt::format("unknown method '{}' ({})", *name, method_names()));
    o.method = c->method();
  }
  o.target = read_target(r, scope);
  r.reject_unknown();
  return o;
}

} // namespace

std::optional<std::pair<int, int>> parse_angular(std::string_view text) {
  const std::size_t x = text.find('x');
  if (x == std::string_view::npos) return std::nullopt;
  int m1 = 0, m2 = 0;
  const auto a = std::from_chars(text.data(), text.data() + x, m1);
  const auto b = std::from_chars(text.data() + x + 1, text.data() + text.size(), m2);
  if (a.ec != std::errc() || a.ptr != text.data() + x || b.ec != std::errc() || b.ptr != text.data() + text.size())
    return std::nullopt;
  if (m1 < 1 || m2 < 1 || m1 > kMaxAngular || m2 > kMaxAngular) return std::nullopt;
  return std::pair{m1, m2};
}

void apply_cook_config(std::string_view json_text, const fs::path& file, CookSettings& s, CookCliConfig* cli) {
  json doc;
  try {
    doc = json::parse(json_text.begin(), json_text.end());
  } catch (const json::parse_error& e) {
    // nlohmann's message carries the line and column.
    throw CookError(CookErrorKind::invalid_arguments, file.string(), fmt::format("byte {}", e.byte), "invalid JSON: " + std::string(e.what()));
  } catch (const json::exception& e) {
    // Not a parse_error: a number out of double's range ("1e999") is out_of_range (found by
    // fuzz.cook_config_fuzz; it escaped as an internal error).
    throw CookError(CookErrorKind::invalid_arguments, file.string(), "", "invalid JSON: " + std::string(e.what()));
  }
  Reader r(doc, "", file);
  s.config_file = file;

  if (const json* m = r.find("method")) {
    std::vector<json> names = m->is_array() ? std::vector<json>(m->begin(), m->end()) : std::vector<json>{*m};
    if (names.empty()) r.fail("method", "names no method");
    s.methods.clear();
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string where = m->is_array() ? fmt::format("method[{}]", i) : "method";
      if (!names[i].is_string()) r.fail(where, fmt::format("must be a method name, not {}", names[i].dump()));
      const Codec* c = find_codec(names[i].get<std::string>());
      if (!c) r.fail(where, fmt::format("unknown method '{}' ({})", names[i].get<std::string>(), method_names()));
      if (std::find(s.methods.begin(), s.methods.end(), c->method()) != s.methods.end())
        r.fail(where, fmt::format("method '{}' is listed twice", names[i].get<std::string>()));
      s.methods.push_back(c->method());
    }
  }
  if (auto v = r.integer<std::size_t>("clusters")) s.clusters = *v;
  if (auto v = r.integer<std::uint32_t>("exemplars")) s.exemplars = *v;
  if (auto v = r.sparsity("sparsity")) s.sparsity = *v;
  if (auto v = r.number("error")) s.epsilon = *v;
  if (auto v = r.number("train_fraction")) s.train_fraction = *v;
  if (auto v = read_target(r, "")) s.target = *v;
  if (auto v = r.string("angular")) {
    const auto a = parse_angular(*v);
    if (!a) r.fail("angular", fmt::format("'{}' is not m1xm2 with 1..{} each", *v, kMaxAngular));
    s.bake.m1 = a->first;
    s.bake.m2 = a->second;
  }
  if (auto v = r.integer<int>("resolution")) s.placement.resolution = *v;
  if (auto v = r.integer<int>("spp")) s.bake.incident_samples = *v;
  if (auto v = r.integer<int>("lod_levels")) s.lod_levels = *v;
  if (auto v = r.boolean("chroma_subsample")) s.chroma_subsample = *v;
  if (auto v = r.boolean("cluster_means")) s.cluster_means = *v;
  if (auto v = r.string("placement")) {
    if (*v == "auto") s.placement.mode = PlacementMode::automatic;
    else if (*v == "texel") s.placement.mode = PlacementMode::texel;
    else if (*v == "vertex") s.placement.mode = PlacementMode::vertex;
    else r.fail("placement", fmt::format("'{}' is not auto, texel or vertex", *v));
  }
  if (const json* e = r.find("environment")) {
    ImportOptions::EnvironmentOverride env;
    if (e->is_array() && e->size() == 3 && std::all_of(e->begin(), e->end(), [](const json& c) { return c.is_number(); })) {
      glm::vec3 c((*e)[0].get<float>(), (*e)[1].get<float>(), (*e)[2].get<float>());
      for (int k = 0; k < 3; ++k)
        if (!(std::isfinite(c[k]) && c[k] >= 0.0f)) r.fail("environment", "colour components must be finite and >= 0");
      env.color = c;
    } else if (e->is_string() && !e->get<std::string>().empty()) {
      const fs::path p(e->get<std::string>());
      env.hdr_path = p.is_absolute() ? p : file.parent_path() / p;
    } else {
      r.fail("environment", fmt::format("must be [r, g, b] or the path of a lat-long .hdr, not {}", e->dump()));
    }
    s.environment = env;
  }
  if (auto v = r.integer<std::uint64_t>("seed")) s.seed = *v;
  if (auto v = r.integer<int>("threads")) s.threads = *v;
  if (auto v = r.integer<std::size_t>("memory_budget_mb")) s.memory_budget_mb = *v;
  if (auto v = r.integer<std::size_t>("cache_limit_mb")) s.cache_limit_mb = *v;
  if (auto v = r.path("cache")) s.cache_dir = *v;
  const auto output = r.path("output");
  const auto report = r.path("report");
  const auto quiet = r.boolean("quiet");
  if (cli) *cli = {output, report, quiet};
  if (const json* objects = r.find("objects")) {
    Reader table(*objects, "objects", file);
    for (const auto& [name, value] : objects->items()) {
      table.find(name); // consumed: every name is allowed here, cook_scene checks it exists
      Reader o(value, "objects." + name, file);
      s.objects[name] = read_object(o, "objects." + name + ".");
    }
  }
  r.reject_unknown();
  // The values' meaning, by the one validator of cook settings, named by this file's keys.
  try {
    check_cook_values(s);
  } catch (const CookError& e) {
    throw CookError(e.kind(), file.string(), e.where(), e.what_only());
  }
}

namespace {

std::string config_path(const fs::path& p, const fs::path& config_dir) {
  if (config_dir.empty()) return p.generic_string();
  const fs::path abs = fs::weakly_canonical(fs::absolute(p));
  const fs::path dir = fs::weakly_canonical(fs::absolute(config_dir));
  const fs::path rel = abs.lexically_relative(dir);
  if (!rel.empty() && *rel.begin() != "..") return rel.generic_string();
  return abs.generic_string();
}

json sparsity_json(const std::array<std::uint32_t, 3>& t) { return json::array({t[0], t[1], t[2]}); }

void put_target(json& doc, const QualityTarget& t) {
  if (t.kind == QualityTarget::Kind::psnr) doc["target_psnr"] = t.value;
  else doc["budget"] = static_cast<std::uint64_t>(t.value);
}

} // namespace

std::string cook_config_json(const CookSettings& s, const fs::path& config_dir, const CookCliConfig* cli) {
  json doc = json::object();
  json methods = json::array();
  for (Method m : s.methods) methods.push_back(std::string(method_traits(m).name));
  doc["method"] = methods;
  doc["clusters"] = s.clusters;
  if (s.exemplars) doc["exemplars"] = *s.exemplars;
  if (s.sparsity) doc["sparsity"] = sparsity_json(*s.sparsity);
  doc["error"] = s.epsilon;
  doc["train_fraction"] = s.train_fraction;
  if (s.target) put_target(doc, *s.target);
  doc["angular"] = fmt::format("{}x{}", s.bake.m1, s.bake.m2);
  doc["resolution"] = s.placement.resolution;
  doc["spp"] = s.bake.incident_samples;
  doc["lod_levels"] = s.lod_levels;
  doc["chroma_subsample"] = s.chroma_subsample;
  doc["cluster_means"] = s.cluster_means;
  doc["placement"] = s.placement.mode == PlacementMode::texel    ? "texel"
                     : s.placement.mode == PlacementMode::vertex ? "vertex"
                                                                 : "auto";
  if (s.environment) {
    if (s.environment->color) {
      const glm::vec3 c = *s.environment->color;
      doc["environment"] = json::array({c.x, c.y, c.z});
    } else if (!s.environment->hdr_path.empty()) {
      doc["environment"] = config_path(s.environment->hdr_path, config_dir);
    }
  }
  doc["seed"] = s.seed;
  if (!s.cache_dir.empty()) doc["cache"] = config_path(s.cache_dir, config_dir);
  if (cli) {
    if (cli->output) doc["output"] = config_path(*cli->output, config_dir);
    if (cli->report) doc["report"] = config_path(*cli->report, config_dir);
    if (cli->quiet) doc["quiet"] = *cli->quiet;
  }
  if (!s.objects.empty()) {
    json objects = json::object();
    for (const auto& [name, o] : s.objects) {
      json e = json::object();
      if (o.resolution) e["resolution"] = *o.resolution;
      if (o.spp) e["spp"] = *o.spp;
      if (o.clusters) e["clusters"] = *o.clusters;
      if (o.exemplars) e["exemplars"] = *o.exemplars;
      if (o.sparsity) e["sparsity"] = sparsity_json(*o.sparsity);
      if (o.epsilon) e["error"] = *o.epsilon;
      if (o.train_fraction) e["train_fraction"] = *o.train_fraction;
      if (o.chroma_subsample) e["chroma_subsample"] = *o.chroma_subsample;
      if (o.method) e["method"] = std::string(method_traits(*o.method).name);
      if (o.target) put_target(e, *o.target);
      objects[name] = e;
    }
    doc["objects"] = objects;
  }
  return doc.dump(2) + "\n";
}

void load_cook_config(const fs::path& file, CookSettings& settings, CookCliConfig* cli) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec) throw CookError(CookErrorKind::io, file.string(), "", "cannot read: " + ec.message());
  if (size > kMaxConfigBytes)
    throw CookError(CookErrorKind::invalid_arguments, file.string(), "", fmt::format("{} bytes, over the 1 MiB a config may have", size));
  std::ifstream in(file, std::ios::binary);
  std::string text(static_cast<std::size_t>(size), '\0');
  if (!in.read(text.data(), static_cast<std::streamsize>(size)))
    throw CookError(CookErrorKind::io, file.string(), "", "cannot read");
  apply_cook_config(text, file, settings, cli);
}

} // namespace slf::cook
