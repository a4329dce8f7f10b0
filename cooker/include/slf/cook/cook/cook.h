// SPDX-License-Identifier: Apache-2.0
// Cooking a scene: import -> place -> bake (through the RawSlf cache) -> cluster -> encode
// (through the encoding cache) -> write, the library function behind `slf-cook` (STYLE.md 1:
// the tool parses arguments and calls this with one settings struct). docs/cook.md describes
// the outputs, the caches and the report.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "slf/cook/common/cook_error.h"
#include "slf/cook/common/progress.h"
#include "slf/cook/cook/target_search.h"
#include "slf/cook/encode/encode_object.h"
#include "slf/cook/import/gltf_import.h"
#include "slf/cook/measure/lod_metrics.h"
#include "slf/cook/place/placement.h"
#include "slf/cook/bake/slf_bake.h"

namespace slf::cook {

// Ranges of the cook's parameters, shared by the flags, the JSON config and cook_scene.
inline constexpr std::size_t kMaxClusters = 65535;
inline constexpr std::size_t kMaxMemoryBudgetMb = std::size_t{1} << 24; // 16 TiB
inline constexpr std::size_t kMaxCacheLimitMb = std::size_t{1} << 30;   // 1 PiB: any real disk
inline constexpr std::uint32_t kMaxExemplars = 65535;
inline constexpr std::uint32_t kMaxSparsity = 65536;
inline constexpr int kMaxAngular = 256;
inline constexpr int kMaxSpp = 1 << 20;
inline constexpr int kMaxLodLevels = 17; // lod_level_count(kMaxSparsity)
inline constexpr double kMaxTargetPsnr = 200.0;          // dB: beyond fp16's reach anyway
inline constexpr double kMaxBudget = 1099511627776.0;    // bytes (1 TiB) per object
inline constexpr std::array<std::uint32_t, 3> kDefaultSparsity{32, 16, 16}; // the paper's t (Y, Cb, Cr)

// Per-object settings that replace the scene-wide ones for one object (the config's
// "objects" table, keyed by object name: the glTF node's name, else the mesh's). Unset fields
// keep the scene-wide value.
struct ObjectOverrides {
  std::optional<int> resolution;
  std::optional<int> spp;
  std::optional<std::size_t> clusters;
  std::optional<std::uint32_t> exemplars;
  std::optional<std::array<std::uint32_t, 3>> sparsity;
  std::optional<double> epsilon;
  std::optional<double> train_fraction; // CEOB's, for this object's clusters
  std::optional<bool> chroma_subsample;
  // This object's own method: in every asset of the cook (one per listed method) the object is
  // encoded with it, once (an emitter in CPCA, the glossy objects in CEOB).
  std::optional<Method> method;
  // The target mode (target_search.h): this object's own target, which replaces the scene's
  // (of either kind). Then epsilon (CEOB) or t (the others) is searched, t being the cap. An
  // object with its own epsilon and no target of its own is not searched: it keeps that epsilon.
  std::optional<QualityTarget> target;
  friend bool operator==(const ObjectOverrides&, const ObjectOverrides&) = default;
};

struct CookSettings {
  std::filesystem::path scene;      // .gltf or .glb
  std::filesystem::path output_dir; // receives <stem>.slf and <stem>.gltf/.glb (<stem>.<method>.* for several methods)
  std::vector<Method> methods{Method::ceob};
  std::size_t clusters = 8;                           // tau, per plane
  // k: CEOB exemplar pairs, K-SVD atoms. Unset: each method's default (Codec::resolve: CEOB 16,
  // the paper's; K-SVD max(64, 2 t) per plane, as K-SVD needs k >= t). CPCA uses k = t.
  std::optional<std::uint32_t> exemplars;
  // t per plane (Y, Cb, Cr). Unset: kDefaultSparsity, as each method takes it (Codec::resolve:
  // K-SVD's t is then at most a given k).
  std::optional<std::array<std::uint32_t, 3>> sparsity;
  double epsilon = 0.0;                               // CEOB error threshold (docs/codecs.md)
  // CEOB: the fraction of each cluster it trains its exemplars on, in (0, 1] (ceob.h: at least
  // k HRDFs); every HRDF is then encoded. Smaller trains faster at some cost in quality.
  double train_fraction = 0.5;
  bool chroma_subsample = false;                      // encode Cb, Cr at half angular resolution
  // CEOB: encode a cluster less its mean where that measures better (CodecParams::cluster_means);
  // false is the paper's codec.
  bool cluster_means = true;
  // CEOB without annealing: the singular-basis start pairs (CodecParams::anneal), in a fraction
  // of the time. The editor's preview while the trained encoding runs; never in a config.
  bool ceob_preview = false;
  // The target mode for every object without its own (config "target_psnr" or "budget",
  // --target-psnr / --budget): CEOB searches epsilon, the other methods t (target_search.h).
  std::optional<QualityTarget> target;
  int lod_levels = 4;                                 // LOD levels measured and advertised, >= 1
  PlacementOptions placement;                         // resolution_overrides come from `objects`
  BakeParams bake;                                    // m1, m2, incident_samples (spp), ...
  std::optional<ImportOptions::EnvironmentOverride> environment;
  std::map<std::string, ObjectOverrides> objects;     // every name must be an object of the scene
  std::filesystem::path cache_dir;                    // empty: no cache
  std::filesystem::path config_file; // where these settings came from (messages, dependencies); may be empty
  std::uint64_t seed = 1;
  int threads = 0;
  // MiB of baked RawSlf (4 bytes a value) kept in memory between the stages; objects beyond it
  // live on disk (their cache entry, or a spill file in the output folder) and are read back for
  // each stage, so that a cook needs about this plus its largest object (docs/cook.md, "Memory").
  // 0 streams every object. Like threads, a machine setting: not written into configs.
  std::size_t memory_budget_mb = 1024;
  // With a cache: MiB the cache folder may hold after the cook; the least recently used entries
  // beyond it are removed (common/cache_folder.h), never this cook's or one used in the last
  // hour (a concurrent cook's). 0: no limit. A machine setting, like memory_budget_mb.
  std::size_t cache_limit_mb = 0;
  bool write_gltf = true; // also write the scene referencing the asset (docs/cook.md)
};

// Checks every value against the ranges above; throws CookError (invalid_arguments, file
// "settings") whose where() is the setting's config key path ("clusters", "sparsity[1]",
// "objects.Floor.resolution"). The one validator of cook settings: the JSON config reader and
// slf-cook's flags both apply their values and then call it, each naming its own source (the
// config file, or the flag), so a bad value gets the same message either way.
void check_cook_values(const CookSettings& settings);
// check_cook_values, and that the settings are complete (methods, output folder). cook_scene
// calls it first.
void check_cook_settings(const CookSettings& settings);

struct CookObjectReport {
  std::string name;
  std::string placement; // the placement report's reason
  int resolution = 0;    // texel grid side (0 in vertex mode)
  std::size_t hrdfs = 0;
  bool cache_hit = false; // the RawSlf came from the cache
  // With a cache: the object's RawSlf entry there (slf-eval --input and slf-ceob-bench read it).
  std::filesystem::path bake_cache_entry;
  double bake_seconds = 0.0;
  double cluster_seconds = 0.0;
  struct Encoding {
    Method method = Method::ceob;
    std::size_t clusters = 0;  // tau as used (at most the HRDF count; 1 for SH, which does not cluster)
    std::array<std::uint32_t, 3> k{}; // k per plane as requested (CPCA: t; K-SVD's default differs per plane)
    // k per plane as stored: at most k, fewer where no cluster needs more (an emitter's
    // near-constant HRDFs need one exemplar; Codec::train). For SH, its t basis functions.
    std::array<std::uint32_t, 3> k_used{};
    std::array<std::uint32_t, 3> sparsity{};
    // Coefficients stored per HRDF, the mean per plane: t where epsilon = 0 (for CEOB, fewer
    // only for exactly sparse HRDFs), fewer where epsilon lets an HRDF stop early.
    std::array<double, 3> mean_coefficients{};
    double epsilon = 0.0;
    std::array<PlaneMetrics, 3> planes;
    PlaneMetrics rgb;
    std::array<std::size_t, 3> bytes{};
    std::size_t raw_bytes = 0; // fp16 RawSlf size
    bool cache_hit = false;    // the encoding came from the cache
    double seconds = 0.0;      // encoding (without clustering); 0 on a cache hit
    std::vector<LodLevelMetrics> lod; // levels 0 .. lod_levels - 1
    // The target mode: what was asked, every trial of the search (epsilon or Y's t, PSNR,
    // bytes) and whether the chosen one (whose epsilon and sparsity are the fields above) met it.
    struct Target {
      QualityTarget asked;
      std::vector<TargetTrial> trials;
      bool met = false;
    };
    std::optional<Target> target;
    std::size_t total_bytes() const { return bytes[0] + bytes[1] + bytes[2]; }
  };
  std::vector<Encoding> encodings; // one per method, in settings order
};

struct CookReport {
  std::vector<CookObjectReport> objects;
  std::vector<std::filesystem::path> outputs;      // every file written
  std::vector<std::filesystem::path> dependencies; // every file the cook read (Scene::files)
  std::vector<std::string> warnings;
  // Work done, for the incremental tests and the report: bake_slf, cluster_object and
  // encode_object calls that ran (cache hits do not count).
  std::size_t bakes = 0, clusterings = 0, encodes = 0;
  // Objects whose RawSlf did not fit the memory budget and streamed from disk, and how many
  // times one was read back (CookSettings::memory_budget_mb).
  std::size_t raw_on_disk = 0, raw_reads = 0;
  // CEOB clusters annealed, and those whose annealing came from memory or the cache instead
  // (of which from the cache folder: ceob.h, CeobMemoUse).
  std::size_t ceob_anneals = 0, ceob_anneal_hits = 0, ceob_anneal_disk_hits = 0;
  // With a cache: its entries and bytes after the cook, and those the limit removed
  // (CookSettings::cache_limit_mb).
  std::uint64_t cache_entries = 0, cache_bytes = 0, cache_pruned_entries = 0, cache_pruned_bytes = 0;
  double import_seconds = 0.0, place_seconds = 0.0, bake_seconds = 0.0, cluster_seconds = 0.0,
         encode_seconds = 0.0, write_seconds = 0.0, total_seconds = 0.0;
};

// The cook's Progress (common/progress.h), stage by stage: "import", "place", "bake",
// "cluster", "encode", "write". done/total count the stage's units (points for the bake;
// object-planes for clustering; object-method pairs for encoding; files for writing); `item`
// names what is being worked on. Every stage reports done = 0 first and done = total last.
// Return false to cancel: cook_scene throws Cancelled and writes nothing. Called on the cook's
// thread or, for the bake, from a worker (never two at once).

// Cooks settings.scene. Every output is staged (staged_file.h) and committed only after all of
// them were written, so a failure or a cancel leaves existing outputs intact. With a cache
// folder, a re-cook with unchanged bake inputs loads each object's RawSlf instead of baking,
// and one with unchanged encoding inputs also loads its encodings instead of clustering and
// encoding. Output bytes do not depend on settings.threads or on cache hits. Throws CookError
// or Cancelled.
CookReport cook_scene(const CookSettings& settings, const Progress& progress = {});

// The report as JSON text (slf-cook --report; docs/cook.md lists the fields).
std::string cook_report_json(const CookReport& report);

// A Make-syntax depfile: "<target>: <dependency> ..." with spaces and '$' escaped, one
// dependency per continued line (what CMake's DEPFILE and Ninja's deps = gcc read).
std::string make_depfile(const std::filesystem::path& target, const std::vector<std::filesystem::path>& dependencies);

} // namespace slf::cook
