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

constexpr size_t kMaxSceneWarnings = 100;

struct Scene {
  std::vector<Vec3> vertices;
  std::vector<Face> faces;
  std::vector<Material> materials;
  std::optional<Camera> camera;
  std::string source;  ///< file it came from, for messages
  /// Problems the reader skipped past, as "file:line: message", each distinct one once (at most
  /// kMaxSceneWarnings; warningCount counts every occurrence). Front ends print them.
  std::vector<std::string> warnings;
  size_t warningCount = 0;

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

/// Segments around a full circle when loadMgf tessellates MGF's curved primitives.
constexpr int kMgfCircleSegments = 32;

/// loadMgf's bounds on the work a file can ask for: nested arrays (xf -a) and includes repeat
/// what they contain multiplicatively, so a 2 KB file can ask for billions of entities. Each bound
/// is an input error naming it. The defaults allow any real scene (a furnished building is a few
/// million entities); at them, a 100-byte file of three nested 1000-instance arrays fails after
/// about 20 s and 1.4 GB (the faces bound) in a Release build on a slow 2-core machine, where
/// entities are read at ~3 M/s. The fuzz target lowers them, so that each input takes well
/// under a second.
struct MgfLimits {
  size_t maxFaces = 10000000;     ///< faces in the scene
  size_t maxEntities = 50000000;  ///< entities read in all, counting each repetition
};

/// Load an MGF 2.0 scene (Greg Ward's Materials and Geometry Format, the format of the classic
/// radiosity test scenes and of RenderPark), with the files it includes. Lengths are taken as
/// they are (MGF's unit is the metre). MGF has no camera; the OBJ reader's
/// "# radgather-camera ..." comment sets one here too.
///
/// Entities (all of MGF 2.0 but ies and fh, which are errors saying so):
///  - # comments, lines continued with a trailing backslash;
///  - i file [xform] (a relative path is relative to the including file), xf [xform] / xf,
///    with -t dx dy dz, -rx/-ry/-rz degrees (counter-clockwise about the axis), -s factor,
///    -mx/-my/-mz, -i N (the arguments up to the next -i or -a repeated N times) and -a N
///    (an array: the context, or the included file, read N times, the arguments up to the next
///    -a or -i applied 0 to N-1 times), as Radiance's xform reads them; each argument acts on
///    the object as transformed by the ones before it. A vertex is transformed by the xf context in effect where it is used. A
///    mirroring transform reverses the polygons so that their front side stays the mirrored
///    front side;
///  - o name / o (accepted, not used);
///  - c, cxy, cspec, cct, cmix (colours), m, rd, ed (materials; m alone is MGF's default
///    material: black, rd 0), and td, rs, ts, ir, sides, checked and ignored: RadGather is
///    diffuse-only and its faces are one-sided, so the specular and transmitting parts are
///    dropped and 2-sided materials (MGF's default without "sides 1") are read as 1-sided: a
///    face reflects and emits on its front side only (RenderPark adds a back face instead);
///  - v, p, n (vertices; a normal is used only as the axis of ring and torus);
///  - f (a polygon of any vertex count, front side by the right-hand rule as in OBJ; concave or
///    non-planar ones are triangulated by the mesher), sph, cyl, cone, prism, ring, torus:
///    tessellated with `circleSegments` (even, in [4, 4096]) segments around every circle,
///    vertices on the exact surface; a sphere has circleSegments/2 bands from pole to pole, a
///    torus circleSegments around its tube. Negative radii (and a negative prism length) make
///    the surfaces face inward, as MGF specifies.
/// Any other entity is skipped with a warning (Scene::warnings, "file:line: unknown entity 'X'
/// skipped"), as MGF's own parser and RenderPark do: RenderPark's hospital has lines such as a
/// bare "0 0 0" where "p 0 0 0" was meant (the vertex then stays at the origin, as in mgflib).
///
/// Colours: a colour's CIE XYZ at luminance Y = 1 (cxy: from (x, y); cspec: the relative
/// spectrum, linear between its equally spaced samples and 0 outside them, integrated against
/// the CIE 1931 2-degree observer from 380 to 780 nm in 5 nm steps; cct: Planck's law; cmix:
/// the colours' XYZ mixed with the given weights), then linear RGB with the Rec. 709 primaries
/// and the equal-energy white point, so that MGF's default colour (x = y = 1/3) is grey. Each
/// rd and ed takes the colour in effect where it is given; a colour without luminance (cxy with
/// y = 0, a spectrum invisible between 380 and 780 nm) makes that rd or ed black, with a warning
/// (as RenderPark does). A colour outside the
/// Rec. 709 gamut (a negative channel; common in measured colours) is desaturated toward the
/// grey of the same luminance just enough to bring that channel to 0, keeping luminance and
/// hue (RenderPark desaturates such colours too).
///  - reflectance = rd * RGB(colour): rd is the luminous (Y) reflectance. A colour too saturated
///    for its rd (a channel above 0.999, physically a reflectance above 1) is desaturated the
///    same way until its largest channel is 0.999; rd above 0.999 gives grey 0.999.
///  - emission: MGF's ed is a diffuse emittance in lm/m^2 (luminous exitance). It is turned
///    into radiance [W m^-2 sr^-1] as ed / (pi * 179 lm/W) * RGB(colour): exitance over pi for
///    a Lambertian emitter, watts at the white luminous efficacy 179 lm/W that Radiance's
///    mgf2rad uses.
/// Scene materials are named after the MGF ones ("default" for the unnamed material, "name#2"
/// for a later variant of a redefined one). Face::sourceLine is the line in `path` (for a face
/// of an included file, the line of the include in `path`).
///
/// Throws rg::Error "file:line: message" for bad input, a message about an included file
/// ending with the include chain, e.g. "b.mgf:3: unknown vertex 'v9' (included from a.mgf:7)":
/// unknown vertices, colours or materials, malformed or non-finite numbers, values
/// outside their ranges, faces with fewer than 3 vertices, degenerate primitives, include
/// cycles, missing files, transforms left open at the end of a file, more faces or entities read
/// than `limits` allow (arrays and includes can repeat a file exponentially); and, as
/// loadObj, an empty scene.
Scene loadMgf(const std::string& path, int circleSegments = kMgfCircleSegments, const MgfLimits& limits = {});

/// Load a scene in the format its extension names (case-insensitive). Formats: .obj (loadObj),
/// .mgf (loadMgf).
/// Any other extension: rg::Error (input) naming the formats. The one entry point for front
/// ends; a new format is one reader and one line in scene/SceneIO.cpp's table.
Scene loadScene(const std::string& path);

/// Check a Scene built in memory with the same rules as loadObj. Throws rg::Error.
void validateScene(const Scene& scene);

} // namespace rg
