#pragma once
// Scene description as read from a file: polygons with a material each, and an optional camera.
#include "geometry/Geometry.h"
#include <string>
#include <vector>
#include <array>
#include <map>
#include <optional>

namespace rg {

struct Material {
  std::string name;
  RGB reflectance;  ///< Kd, diffuse reflectance, each channel in [0,1)
  RGB emission;     ///< Ke, emitted radiance [W m^-2 sr^-1], each channel >= 0
};

/// One Material per distinct (reflectance, emission), appended to `out` in first-use order and
/// named material0, material1, ...: how a scene or mesh rebuilt from arrays (the VTK filters, a
/// saved solution) gets its materials back.
class MaterialInterner {
public:
  explicit MaterialInterner(std::vector<Material>& out) : out_(out) {}
  int operator()(const RGB& reflectance, const RGB& emission) {
    const std::array<double, 6> key{reflectance.r, reflectance.g, reflectance.b, emission.r, emission.g, emission.b};
    auto it = index_.find(key);
    if (it != index_.end()) return it->second;
    const int id = static_cast<int>(out_.size());
    out_.push_back({"material" + std::to_string(id), reflectance, emission});
    index_.emplace(key, id);
    return id;
  }

private:
  std::vector<Material>& out_;
  std::map<std::array<double, 6>, int> index_;
};

struct Camera {
  Vec3 eye{0, 0, 0};
  Vec3 target{0, 0, 1};
  Vec3 up{0, 1, 0};
  double fovyDeg = 40.0;  ///< vertical field of view in degrees
};

/// One input face: a polygon of any vertex count (>= 3), as indices into Scene::vertices.
struct Face {
  std::vector<int> vertices;
  int material = 0;   ///< index into Scene::materials
  int sourceLine = 0; ///< line in the source file (0 if not from a file)
};

struct Scene {
  std::vector<Vec3> vertices;
  std::vector<Face> faces;
  std::vector<Material> materials;
  std::optional<Camera> camera;
  std::string source;  ///< file it came from, for messages

  Bounds bounds() const {
    Bounds b;
    for (const auto& p : vertices) b.extend(p);
    return b;
  }
};

/// Load an OBJ (+ its MTL files) with the RadGather convention: Kd = reflectance, Ke = emitted radiance.
/// A camera is read from a comment line of the form
///   # radgather-camera eye X Y Z target X Y Z up X Y Z fovy DEG
/// Throws rg::Error with file and line for: missing or unreadable files, OBJ syntax errors,
/// non-finite coordinates, face indices out of range, reflectance outside [0,1), negative or
/// non-finite emission, an empty scene (no faces).
Scene loadObj(const std::string& path);

/// Load a scene in the format its extension names (case-insensitive). Formats: .obj (loadObj).
/// Any other extension: rg::Error (input) naming the formats. The one entry point for front
/// ends; a new format is one reader and one line in scene/SceneIO.cpp's table.
Scene loadScene(const std::string& path);

/// Check a Scene built in memory with the same rules as loadObj. Throws rg::Error.
void validateScene(const Scene& scene);

} // namespace rg
