// SPDX-License-Identifier: Apache-2.0
// slf-info: what is in an .slf file, and whether it is valid. A thin shell over the runtime's
// reader (slf_reader.h); it links slf_runtime only, so it ships with the decoder.
//
//   slf-info FILE.slf             header, section table, per-object (placement, sample lookup)
//                                 and per-plane statistics
//   slf-info FILE.slf --validate  numbered diagnostics (docs/format.md), one per line
//   --json                        the same as one JSON document on stdout
//
// Exit codes (docs/format.md): 0 valid, 1 invalid file, 2 invalid arguments, 3 I/O failure.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "slf/core/version.h"
#include "slf/tool/tool.h"
#include "slf/core/raw_slf.h"
#include "slf/format/slf_reader.h"

namespace {

using namespace slf;
using nlohmann::ordered_json;

using slf::tools::ExitCode;

int exit_code_for(const std::vector<Error>& errors) {
  if (errors.empty()) return static_cast<int>(ExitCode::success);
  for (const Error& e : errors)
    if (e.code != static_cast<std::uint16_t>(Diag::io_error)) return static_cast<int>(ExitCode::invalid_input);
  return static_cast<int>(ExitCode::io);
}

ordered_json diagnostic_json(const Error& e) {
  return {{"id", diag_code(e.code)},
          {"name", diag_name(static_cast<Diag>(e.code))},
          {"file", e.file},
          {"where", e.where},
          {"offset", e.offset},
          {"what", e.what},
          {"message", e.message()}};
}

int validate(const std::string& path, bool json) {
  const std::vector<Error> errors = validate_file(path);
  if (json) {
    ordered_json out{{"file", path}, {"valid", errors.empty()}, {"diagnostics", ordered_json::array()}};
    for (const Error& e : errors) out["diagnostics"].push_back(diagnostic_json(e));
    fmt::print("{}\n", out.dump(2));
  } else {
    for (const Error& e : errors) fmt::print("{} {}\n", diag_code(e.code), e.message());
    if (errors.empty()) fmt::print("{}: valid\n", path);
    else fmt::print("{}: invalid ({} problem{})\n", path, errors.size(), errors.size() == 1 ? "" : "s");
  }
  return exit_code_for(errors);
}

std::string features(std::uint64_t bits) {
  std::string s = fmt::format("{:#x}", bits);
  if (bits & format::kFeatureZstd) s += " (zstd)";
  return s;
}

std::string_view compression_name(format::Compression c) { return c == format::Compression::zstd ? "zstd" : "none"; }

std::string_view placement_name(PlacementKind k) { return k == PlacementKind::vertex ? "vertex" : "texel-grid"; }

// Entries of the sample lookup that name an HRDF (the others are -1: uncovered texels, unused vertices).
std::size_t mapped_entries(const Placement& p) {
  std::size_t mapped = 0;
  for (const std::int32_t v : p.lookup) mapped += v >= 0 ? 1 : 0;
  return mapped;
}

std::string lookup_summary(const Placement& p) {
  if (p.lookup.empty()) return "no sample lookup";
  return fmt::format("sample lookup of {} entries ({} with an HRDF)", p.lookup.size(), mapped_entries(p));
}

// Stored and uncompressed bytes of every section of one plane (or object, kNoPlane).
struct SectionBytes {
  std::uint64_t stored = 0, raw = 0;
};
SectionBytes plane_bytes(const SlfFile& f, std::uint32_t object, std::uint8_t plane) {
  SectionBytes b;
  for (const format::SectionEntry& e : f.sections())
    if (e.object == object && e.plane == plane && e.type >= 1 && e.type <= format::kSectionTypeMax) {
      b.stored += e.stored_size;
      b.raw += e.size;
    }
  return b;
}

int info(const std::string& path, bool json) {
  auto opened = SlfFile::open(path);
  if (!opened) {
    fmt::print(stderr, "slf-info: error: {}\n", opened.error().message());
    return opened.error().code == static_cast<std::uint16_t>(Diag::io_error) ? static_cast<int>(ExitCode::io) : static_cast<int>(ExitCode::invalid_input);
  }
  const SlfFile& f = opened.value();
  auto loaded = load_asset(f);
  if (!loaded) {
    fmt::print(stderr, "slf-info: error: {}\n", loaded.error().message());
    return static_cast<int>(ExitCode::invalid_input);
  }
  const SlfAsset& asset = loaded.value();
  const format::Header& h = f.header();

  ordered_json out;
  out["file"] = path;
  out["header"] = {{"version", fmt::format("{}.{}", h.major, h.minor)},
                   {"header_size", h.header_size},
                   {"file_size", h.file_size},
                   {"required_features", h.required_features},
                   {"optional_features", h.optional_features},
                   {"sections", h.section_count},
                   {"objects", h.object_count}};
  out["sections"] = ordered_json::array();
  for (std::size_t i = 0; i < f.sections().size(); ++i) {
    const format::SectionEntry& e = f.sections()[i];
    out["sections"].push_back({{"index", i},
                               {"type", format::section_type_name(e.type)},
                               {"object", e.object},
                               {"plane", e.plane < 3 ? ordered_json(kPlaneNames[e.plane]) : ordered_json(nullptr)},
                               {"offset", e.offset},
                               {"stored_size", e.stored_size},
                               {"size", e.size},
                               {"compression", compression_name(e.compression)},
                               {"checksum", fmt::format("{:016x}", e.checksum)}});
  }
  out["objects"] = ordered_json::array();
  for (std::uint32_t o = 0; o < asset.objects.size(); ++o) {
    const SlfObject& obj = asset.objects[o];
    ordered_json jo{{"name", obj.name},
                    {"placement",
                     {{"kind", placement_name(obj.placement.kind)},
                      {"width", obj.placement.width},
                      {"height", obj.placement.height},
                      {"vertex_count", obj.placement.vertex_count},
                      {"uv_set", obj.placement.uv_set},
                      {"lookup",
                       {{"present", !obj.placement.lookup.empty()},
                        {"entries", obj.placement.lookup.size()},
                        {"mapped", mapped_entries(obj.placement)}}}}},
                    {"bake",
                     {{"m1", obj.bake.m1}, {"m2", obj.bake.m2}, {"spp", obj.bake.spp}, {"seed", obj.bake.seed}, {"peak", obj.bake.peak}}},
                    {"rgb", {{"psnr_eq5", obj.rgb.psnr_eq5}, {"psnr", obj.rgb.psnr}, {"rmse", obj.rgb.rmse}, {"bytes", obj.rgb.bytes}}},
                    {"planes", ordered_json::array()}};
    for (std::uint8_t p = 0; p < 3; ++p) {
      const SlfPlane& sp = obj.planes[p];
      const EncodedPlane& e = sp.encoded;
      const SectionBytes b = plane_bytes(f, o, p);
      std::size_t layers = 0;
      for (std::size_t i = 0; i < e.n(); ++i) layers = std::max(layers, e.coefficient_count(i));
      std::size_t means = 0; // CEOB clusters encoded less their mean (docs/codecs.md, "Cluster means")
      for (std::size_t c = 0; c < e.clusters(); ++c) means += cluster_has_mean(e, c);
      jo["planes"].push_back({{"plane", kPlaneNames[p]},
                              {"method", method_name(e.method)},
                              {"n", e.n()},
                              {"m1", e.m1},
                              {"m2", e.m2},
                              {"subsample", e.subsample},
                              {"clusters", e.clusters()},
                              {"atoms", e.atoms},
                              {"cluster_means", means},
                              {"tau", sp.params.tau},
                              {"k", sp.params.k},
                              {"t", sp.params.t},
                              {"epsilon", sp.params.epsilon},
                              {"coefficients", e.coefficients.size()},
                              {"lod_layers", layers},
                              {"stored_bytes", b.stored},
                              {"raw_bytes", b.raw},
                              {"codec_bytes", sp.metrics.bytes},
                              {"psnr_eq5", sp.metrics.psnr_eq5},
                              {"psnr", sp.metrics.psnr},
                              {"rmse", sp.metrics.rmse}});
    }
    out["objects"].push_back(std::move(jo));
  }
  if (json) {
    fmt::print("{}\n", out.dump(2));
    return static_cast<int>(ExitCode::success);
  }

  fmt::print("{}: .slf {}.{}, {} bytes, {} sections, {} object{}\n", path, h.major, h.minor, h.file_size, h.section_count,
             h.object_count, h.object_count == 1 ? "" : "s");
  fmt::print("  header {} bytes, required features {}, optional features {}\n", h.header_size,
             features(h.required_features), fmt::format("{:#x}", h.optional_features));
  fmt::print("\n  {:>3}  {:<20} {:>6} {:>5} {:>10} {:>10} {:>10}  {:<5} {}\n", "#", "type", "object", "plane", "offset", "stored",
             "raw", "comp", "xxh3");
  for (std::size_t i = 0; i < f.sections().size(); ++i) {
    const format::SectionEntry& e = f.sections()[i];
    fmt::print("  {:>3}  {:<20} {:>6} {:>5} {:>10} {:>10} {:>10}  {:<5} {:016x}\n", i, format::section_type_name(e.type),
               e.object, e.plane < 3 ? kPlaneNames[e.plane] : "-", e.offset, e.stored_size, e.size,
               compression_name(e.compression), e.checksum);
  }
  for (std::uint32_t o = 0; o < asset.objects.size(); ++o) {
    const SlfObject& obj = asset.objects[o];
    fmt::print("\n  object {} '{}': placement {} {}x{} ({} vertices), UV set {}, {}; bake {}x{}, {} spp, seed {}, peak {}\n", o,
               obj.name, placement_name(obj.placement.kind), obj.placement.width, obj.placement.height,
               obj.placement.vertex_count, obj.placement.uv_set, lookup_summary(obj.placement), obj.bake.m1, obj.bake.m2,
               obj.bake.spp, obj.bake.seed, obj.bake.peak);
    fmt::print("    RGB: PSNR (Eq. 5) {:.2f} dB, PSNR {:.2f} dB, RMSE {:.4g}, {} codec bytes\n", obj.rgb.psnr_eq5, obj.rgb.psnr,
               obj.rgb.rmse, obj.rgb.bytes);
    fmt::print("    {:<3} {:<6} {:>7} {:>7} {:>4} {:>4} {:>4} {:>8} {:>9} {:>6} {:>10} {:>10} {:>10} {:>8} {:>8} {:>10}\n", "",
               "method", "n", "m", "tau", "k", "t", "epsilon", "coeffs", "layers", "stored", "raw", "codec", "PSNR5", "PSNR",
               "RMSE");
    for (std::uint8_t p = 0; p < 3; ++p) {
      const SlfPlane& sp = obj.planes[p];
      const EncodedPlane& e = sp.encoded;
      const SectionBytes b = plane_bytes(f, o, p);
      std::size_t layers = 0;
      for (std::size_t i = 0; i < e.n(); ++i) layers = std::max(layers, e.coefficient_count(i));
      fmt::print("    {:<3} {:<6} {:>7} {:>7} {:>4} {:>4} {:>4} {:>8.3g} {:>9} {:>6} {:>10} {:>10} {:>10} {:>8.2f} {:>8.2f} {:>10.4g}\n",
                 kPlaneNames[p], method_name(e.method), e.n(), fmt::format("{}x{}{}", e.m1, e.m2, e.subsample == 2 ? "/2" : ""),
                 sp.params.tau, sp.params.k, sp.params.t, sp.params.epsilon, e.coefficients.size(), layers, b.stored, b.raw,
                 sp.metrics.bytes, sp.metrics.psnr_eq5, sp.metrics.psnr, sp.metrics.rmse);
    }
  }
  return static_cast<int>(ExitCode::success);
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"slf-info: show the contents of an .slf file, or validate it"};
  app.set_version_flag("--version", std::string("slf-info ") + std::string(slf::kVersion));
  std::string path;
  bool validate_only = false, json = false;
  app.add_option("file", path, "The .slf file")->required();
  app.add_flag("--validate", validate_only, "Check everything; print numbered diagnostics; exit 0 only if valid");
  app.add_flag("--json", json, "Print JSON instead of text");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return static_cast<int>(code == 0 ? ExitCode::success : ExitCode::invalid_arguments);
  }
  return validate_only ? validate(path, json) : info(path, json);
}
