// Cooking a scene: import -> place -> bake (through the RawSlf cache) -> encode -> write,
// the library function behind `slf-cook` (STYLE.md 1: the tool parses arguments and calls
// this with one settings struct).
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "slf/cook/encode_slf.h"
#include "slf/cook/placement.h"
#include "slf/cook/slf_bake.h"

namespace slf::cook {

struct CookSettings {
  std::filesystem::path scene;      // .gltf or .glb
  std::filesystem::path output_dir; // receives <scene stem>.slf (<stem>.<method>.slf for several)
  std::vector<Method> methods{Method::ceob};
  std::size_t clusters = 8;                      // tau, per plane
  std::uint32_t exemplars = 16;                  // k: CEOB pairs, CPCA components, K-SVD atoms
  std::array<std::uint32_t, 3> sparsity{32, 16, 16}; // t per plane (Y, Cb, Cr)
  double epsilon = 0.0;                          // CEOB error threshold (docs/codecs.md)
  PlacementOptions placement;
  BakeParams bake;
  std::filesystem::path cache_dir; // empty: no cache
  std::uint64_t seed = 1;
  int threads = 0;
};

struct CookObjectReport {
  std::string name;
  std::string placement; // the placement report's reason
  std::size_t hrdfs = 0;
  bool cache_hit = false;
  double bake_seconds = 0.0;
  // Per method: the encoding of this object.
  struct Encoding {
    Method method = Method::ceob;
    std::array<PlaneMetrics, 3> planes;
    PlaneMetrics rgb;
    std::array<std::size_t, 3> bytes{};
    std::size_t raw_bytes = 0; // fp16 RawSlf size
    double seconds = 0.0;
  };
  std::vector<Encoding> encodings;
};

struct CookReport {
  std::vector<CookObjectReport> objects;
  std::vector<std::filesystem::path> outputs;
  std::vector<std::string> warnings; // the importer's
  double import_seconds = 0.0;
  double total_seconds = 0.0;
};

// Stage progress: "import", "place", "bake <object>", "encode <object> <method>", "write";
// done/total within the stage. Return false to cancel (cook_scene throws CookCancelled and
// writes nothing).
using CookProgress = std::function<bool(const std::string& stage, std::size_t done, std::size_t total)>;
struct CookCancelled : std::runtime_error {
  CookCancelled() : std::runtime_error("cancelled") {}
};

// Cooks settings.scene. Outputs are written only after every object encoded, each through a
// temporary file and a rename, so a failure leaves existing outputs intact. Throws ImportError
// for a bad scene, std::invalid_argument for bad settings (naming them), std::runtime_error
// for I/O (naming the path), CookCancelled when progress asked to stop.
CookReport cook_scene(const CookSettings& settings, const CookProgress& progress = {});

// The report as JSON text (slf-cook --report).
std::string cook_report_json(const CookReport& report);

} // namespace slf::cook
