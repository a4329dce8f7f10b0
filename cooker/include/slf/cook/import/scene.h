// SPDX-License-Identifier: Apache-2.0
// The imported scene: what the glTF importer (gltf_import.h) hands to sample placement, the
// bake and the reference renderer. Plain value types, all geometry in world space, every
// index checked, every float finite, so later stages need no validation of their own.
//
// Conventions:
// - Units are the glTF file's (metres by the glTF spec); colours are linear RGB.
// - Triangles are counter-clockwise seen from the side their geometric normal
//   cross(p1 - p0, p2 - p0) points to; a mirroring node transform has already been undone by
//   swapping two corners, so geometric and shading normals agree on every instance.
// - Tangents are glTF's: xyz a unit tangent orthogonal to the normal, w = +1 or -1 with the
//   bitangent cross(n, t.xyz) * w; slf::frame_from_normal_tangent (tangent_frame.h) builds
//   the frame. An empty `tangents` means frame_from_normal.
// - Texture images keep their 8-bit texels as decoded; the colour space belongs to the use
//   (TextureRef::srgb), and fetch() linearises sRGB-encoded uses exactly (IEC 61966-2-1).
//
// Ownership: a Scene owns everything it holds; nothing points into the source file. Thread
// safety: const access from any number of threads; the free functions are pure.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace slf::cook {

// ---- textures ------------------------------------------------------------------------------

// A decoded PNG or JPEG: width x height texels, RGBA8, rows top to bottom (the glTF UV origin
// is the top-left corner, so v = 0 is row 0). Grey and grey-alpha images are expanded to RGBA,
// 16-bit PNGs are reduced to 8 bits; a missing alpha channel reads as 255.
struct Image {
  std::string name; // the glTF image's name, else its URI, else "image N"
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba; // width * height * 4

  // Texel (x, y) with x in [0, width) and y in [0, height), each channel in [0, 1]; `srgb`
  // linearises R, G and B (never alpha). Precondition: the coordinates are in range.
  glm::vec4 fetch(int x, int y, bool srgb) const;
};

enum class Wrap { repeat, clamp_to_edge, mirrored_repeat };

// A material's use of an image. `image` < 0 means no texture (the factor alone applies).
struct TextureRef {
  int image = -1;       // index into Scene::images
  int texcoord = 0;     // 0 = TEXCOORD_0, 1 = TEXCOORD_1
  bool srgb = false;    // base colour, emissive and specular colour are sRGB-encoded
  Wrap wrap_s = Wrap::repeat;
  Wrap wrap_t = Wrap::repeat;
  bool nearest = false; // the sampler asks for nearest magnification

  bool present() const { return image >= 0; }
};

// Bilinear (or nearest) lookup of `ref` at `uv` with the reference's wrap modes, linearised
// when ref.srgb. Returns (1, 1, 1, 1) when the reference has no image, so that multiplying a
// factor by it is always right. Precondition: ref.image indexes `images` when present.
glm::vec4 sample(const std::vector<Image>& images, const TextureRef& ref, glm::vec2 uv);

// ---- materials -----------------------------------------------------------------------------

// A conductor with a complex index of refraction eta + i k per RGB channel, replacing the
// metallic-roughness Fresnel (the roughness still applies unless perfect_specular is set).
struct Conductor {
  std::string preset; // "gold", "silver", "gold-pbrt", "silver-pbrt" (metal_ior.h), or "custom"
  glm::vec3 eta{1.0f};
  glm::vec3 k{0.0f};
};

enum class AlphaMode { opaque, mask, blend };

// glTF 2.0 metallic-roughness plus the extensions the bake uses. Defaults are the glTF
// defaults, and also the material of a primitive that names none.
struct Material {
  std::string name; // the glTF name, else "material N"; "default" for the implicit one

  glm::vec4 base_color_factor{1.0f};
  TextureRef base_color_texture; // sRGB; RGB multiplies the factor, A the opacity
  float metallic_factor = 1.0f;
  float roughness_factor = 1.0f;
  TextureRef metallic_roughness_texture; // linear; G = roughness, B = metallic
  TextureRef normal_texture;             // linear; tangent-space normal map
  float normal_scale = 1.0f;
  glm::vec3 emissive_factor{0.0f};
  TextureRef emissive_texture;           // sRGB
  float emissive_strength = 1.0f;        // KHR_materials_emissive_strength

  float ior = 1.5f;                      // KHR_materials_ior (0 or >= 1; 0 = infinite)
  float specular_factor = 1.0f;          // KHR_materials_specular
  TextureRef specular_texture;           // linear; A multiplies specular_factor
  glm::vec3 specular_color_factor{1.0f};
  TextureRef specular_color_texture;     // sRGB; RGB multiplies specular_color_factor

  std::optional<Conductor> conductor;    // extras "slf_conductor" (docs/import.md)
  bool perfect_specular = false;         // extras "slf_perfect_specular": a delta mirror lobe

  AlphaMode alpha_mode = AlphaMode::opaque;
  float alpha_cutoff = 0.5f;
  bool double_sided = false;

  // Emitted radiance scale: emissive_factor * emissive_strength (the texture multiplies it).
  glm::vec3 emission() const { return emissive_factor * emissive_strength; }
  bool emissive() const;
};

// ---- geometry ------------------------------------------------------------------------------

// One glTF primitive of one node instance, as an indexed triangle list in world space. All
// per-vertex arrays have positions.size() entries or are empty; every index is below
// positions.size().
struct Primitive {
  std::string name; // "mesh 'Floor' primitive 0 (node 'Floor.001')", for messages

  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;   // unit length; always present
  std::vector<glm::vec4> tangents;  // glTF tangents; empty when the primitive has no UVs
  // The tangents the importer generated, in the glTF primitive's local space: the TANGENT
  // attribute the cooked glTF gains so that a runtime builds the bake's frames. Empty when
  // the file has TANGENT, when it has no NORMAL (glTF then ignores TANGENT: the importer
  // generates both in world space), or when the generated ones needed repair.
  std::vector<glm::vec4> generated_tangents;
  std::vector<glm::vec2> texcoord0; // empty when the file has no TEXCOORD_0
  std::vector<glm::vec2> texcoord1; // empty when the file has no TEXCOORD_1
  std::vector<glm::vec4> colors;    // COLOR_0 as linear RGBA (alpha 1 for RGB); may be empty
  std::vector<std::uint32_t> indices; // 3 per triangle

  int material = 0;          // index into Scene::materials (the default material is there too)
  bool area_light = false;   // its material emits: the bake samples it as an area light

  int gltf_mesh = -1;        // where it came from, for reports
  int gltf_primitive = -1;
  int gltf_node = -1;

  std::size_t triangle_count() const { return indices.size() / 3; }
};

// One node's instance of one glTF mesh: an "object" for sample placement.
struct Mesh {
  std::string name; // the node's name, else the mesh's, else "node N"
  std::vector<Primitive> primitives;
};

// ---- lights, environment, cameras ------------------------------------------------------------

enum class LightType { point, spot, directional };

// A KHR_lights_punctual light placed by its node. Intensity is in the glTF units: candela
// (lm/sr) for point and spot lights, lux (lm/m^2) for directional lights.
struct PunctualLight {
  std::string name;
  LightType type = LightType::point;
  glm::vec3 color{1.0f};
  float intensity = 1.0f;
  float range = 0.0f;               // 0 = infinite
  glm::vec3 position{0.0f};         // world space (point and spot)
  glm::vec3 direction{0, 0, -1};    // unit, world space, the direction light travels (spot, directional)
  float inner_cone_angle = 0.0f;    // radians (spot)
  float outer_cone_angle = 0.7853982f;
  // > 0 (from the light's extras "radius", point lights only): a small spherical light of
  // this world-space radius emitting the same intensity, i.e. uniform radiance
  // color * intensity / (pi * radius^2) over its surface.
  float radius = 0.0f;
};

// An emissive primitive, which the bake samples as an area light.
struct AreaLight {
  int mesh = -1;      // index into Scene::meshes
  int primitive = -1; // index into that mesh's primitives
  glm::vec3 emission{0.0f}; // the material's emission() (an emissive texture multiplies it)
  float area = 0.0f;        // world-space surface area of the primitive's triangles
};

// Light from infinitely far away. A constant colour or a lat-long (equirectangular) radiance
// image: u = 0.5 + atan2(d.x, -d.z) / (2 pi), v = acos(d.y) / pi for a unit direction d
// towards the sky (+Y up, as in glTF), row 0 at the zenith.
struct Environment {
  enum class Kind { none, constant, lat_long };
  Kind kind = Kind::none;
  glm::vec3 color{0.0f};            // Constant: the radiance; LatLong: a scale on the image
  std::filesystem::path hdr_path;   // LatLong: the caller's .hdr file
  int width = 0, height = 0;        // LatLong: the decoded image
  std::vector<float> rgb;           // LatLong: width * height * 3 linear radiance values
  bool is_default_sky = false;      // the scene had no light and got the default white sky
};

// A glTF camera placed by its node, for reference renders. It looks down -Z of its node with
// +Y up; `world_from_camera` is that frame without scale (columns: right, up, back, position).
struct Camera {
  std::string name;
  bool orthographic = false;
  glm::mat4 world_from_camera{1.0f};
  float yfov = 0.0f;         // radians (perspective)
  float aspect_ratio = 0.0f; // 0 = use the image's
  float znear = 0.0f;
  float zfar = 0.0f;         // 0 = infinite (perspective)
  float xmag = 0.0f, ymag = 0.0f; // half extents (orthographic)

  glm::vec3 position() const { return glm::vec3(world_from_camera[3]); }
  glm::vec3 forward() const { return -glm::vec3(world_from_camera[2]); }
  glm::vec3 up() const { return glm::vec3(world_from_camera[1]); }
};

// ---- the report --------------------------------------------------------------------------------

// Stable warning ids (docs/import.md lists them); the message names the file and the element.
enum class ImportWarningCode {
  skipped_non_triangles = 1,     // points or lines primitive skipped
  dropped_non_finite = 2,        // triangles with NaN/Inf positions dropped
  incomplete_triangles = 3,     // an index count not a multiple of 3 (or < 3 for strips/fans)
  unsupported_extension = 4,    // used (not required) extension that import ignores
  repaired_attributes = 5,      // non-finite or zero normals/tangents/UVs replaced
  ignored_tangents = 6,         // file tangents dropped because normals were generated
  default_sky = 7,              // no light at all: the default white sky was added
  empty_primitive = 8,          // a primitive with no triangles left
  unused_feature = 9,           // morph targets, skins, non-default scenes: ignored
};

struct ImportWarning {
  ImportWarningCode code;
  std::string message;
};

struct ImportStats {
  std::size_t meshes = 0, primitives = 0, triangles = 0, vertices = 0;
  std::size_t dropped_nonfinite_triangles = 0; // Embree would have dropped these silently
  std::size_t nonfinite_vertices = 0;          // vertices with a NaN or Inf position
  std::size_t generated_normals = 0;           // primitives whose normals were generated
  std::size_t generated_tangents = 0;          // primitives whose tangents were generated
  std::size_t draco_primitives = 0;
  std::size_t skipped_primitives = 0;          // points/lines/empty
};

// ---- the scene ---------------------------------------------------------------------------------

struct Scene {
  std::filesystem::path source;   // the file imported
  // Every file the import read, canonical: the scene file, then its buffers and images (each
  // once, in reading order). What a build system's depfile lists.
  std::vector<std::filesystem::path> files;
  std::vector<Mesh> meshes;
  // Materials in glTF order, then (if any primitive needs it) the default material last.
  std::vector<Material> materials;
  std::vector<Image> images;
  std::vector<PunctualLight> lights;
  std::vector<AreaLight> area_lights;
  Environment environment;
  std::vector<Camera> cameras;    // in node order
  std::vector<ImportWarning> warnings;
  ImportStats stats;

  // True when the scene emits light from anywhere (lights, emissive triangles, environment).
  bool has_light() const;
};

} // namespace slf::cook
