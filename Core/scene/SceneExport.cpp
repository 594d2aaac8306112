#include "scene/SceneExport.h"
#include "Error.h"
#include "io/Stats.h"

#include <nlohmann/json.hpp>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace rg {
namespace {

void writePly(const std::string& path, const std::vector<const Patch*>& patches) {
  std::vector<float> xyz;
  std::vector<int32_t> tri;
  for (const Patch* p : patches) {
    const int base = int(xyz.size() / 3);
    for (int i = 0; i < p->poly.n; ++i)
      for (int c = 0; c < 3; ++c) xyz.push_back(static_cast<float>(p->poly.v[i][c]));
    for (int i = 1; i + 1 < p->poly.n; ++i) {  // fan: triangles and convex quads
      tri.push_back(base);
      tri.push_back(base + i);
      tri.push_back(base + i + 1);
    }
  }
  std::ofstream f(path, std::ios::binary);
  if (!f) throw Error("cannot write " + path, ErrorKind::IO);
  f << "ply\nformat binary_little_endian 1.0\ncomment RadGather patches, CCW around the normal\n"
    << "element vertex " << xyz.size() / 3 << "\nproperty float x\nproperty float y\nproperty float z\n"
    << "element face " << tri.size() / 3 << "\nproperty list uchar int vertex_indices\nend_header\n";
  f.write(reinterpret_cast<const char*>(xyz.data()), std::streamsize(xyz.size() * sizeof(float)));
  for (size_t t = 0; t < tri.size(); t += 3) {
    const unsigned char three = 3;
    f.write(reinterpret_cast<const char*>(&three), 1);
    f.write(reinterpret_cast<const char*>(&tri[t]), 3 * sizeof(int32_t));
  }
  if (!f) throw Error("cannot write " + path, ErrorKind::IO);
}

nlohmann::json vec(const Vec3& v) { return {v.x, v.y, v.z}; }
nlohmann::json rgb(const RGB& c) { return {c.r, c.g, c.b}; }

} // namespace

void exportScene(const std::string& dir, const PatchMesh& mesh, const std::optional<Camera>& camera) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("cannot create directory " + dir + ": " + ec.message(), ErrorKind::IO);
  std::vector<std::vector<const Patch*>> byMaterial(mesh.materials.size());
  for (const Patch& p : mesh.patches) byMaterial.at(size_t(p.material)).push_back(&p);
  nlohmann::json j;
  j["format"] = "radgather-export-1";
  j["materials"] = nlohmann::json::array();
  for (size_t m = 0; m < mesh.materials.size(); ++m) {
    if (byMaterial[m].empty()) continue;
    const std::string file = "mat_" + std::to_string(m) + ".ply";
    writePly((std::filesystem::path(dir) / file).string(), byMaterial[m]);
    double area = 0;
    nlohmann::json normals = nlohmann::json::array();  // per triangle: the patch's normal
    for (const Patch* p : byMaterial[m]) {
      area += p->area;
      for (int i = 1; i + 1 < p->poly.n; ++i) normals.push_back(vec(p->normal));
    }
    j["materials"].push_back({{"name", mesh.materials[m].name},
                              {"reflectance", rgb(mesh.materials[m].reflectance)},
                              {"emission", rgb(mesh.materials[m].emission)},
                              {"patches", byMaterial[m].size()},
                              {"area", area},
                              {"triangle_normals", normals},
                              {"ply", file}});
  }
  j["bounds"] = {{"min", vec(mesh.bounds.lo)}, {"max", vec(mesh.bounds.hi)}};
  j["patches"] = mesh.patches.size();
  if (camera)
    j["camera"] = {{"eye", vec(camera->eye)}, {"target", vec(camera->target)},
                   {"up", vec(camera->up)}, {"fovy_deg", camera->fovyDeg}};
  writeTextFile((std::filesystem::path(dir) / "scene.json").string(), j.dump(2) + "\n");
}

} // namespace rg
