// OBJ/MTL scene loading for RadGather, in one strict pass: every line of the OBJ and of every
// MTL it references is checked, and any problem is reported as "file:line: message" (a
// malformed number, "nan", an unknown keyword or material is an error, not a silent 0 or a
// default). The same pass resolves the face indices (relative and forward references), reads
// the camera comment and the materials, and the Scene is built from it directly.
//
// Numbers are parsed with std::from_chars (correctly rounded, locale-independent): a
// reflectance written as 0.73 in the MTL is exactly the double 0.73 in the Scene. The helpers
// for numbers, messages and files are shared with the MGF reader (scene/ParseUtil.h).

#include "scene/Scene.h"
#include "scene/ParseUtil.h"
#include "Error.h"

#include <cctype>
#include <climits>
#include <cmath>
#include <filesystem>
#include <map>
#include <string_view>

namespace rg {
namespace {

namespace fs = std::filesystem;
using namespace detail;

// ---------------------------------------------------------------------------------------
// MTL pre-validation

struct MtlMaterial {
  std::string name;
  RGB kd{0.0}, ke{0.0};
  std::string file;
  int line = 0;      ///< newmtl line
  int kdLine = 0;    ///< line of the Kd statement (0: none)
  int keLine = 0;
};

struct MtlSet {
  std::vector<MtlMaterial> materials;
  std::map<std::string, int, std::less<>> byName;
};


void parseMtl(const std::string& file, std::string_view text, MtlSet& set) {
  std::vector<std::string_view> toks;
  int current = -1;
  const size_t firstNew = set.materials.size();

  auto rgbValue = [&](int line, std::string_view kw) {
    if (toks.size() != 4)
      fail(file, line, std::string(kw) + " needs 3 numbers (r g b), got " +
                           std::to_string(toks.size() - 1) + " values");
    RGB c;
    for (int i = 0; i < 3; ++i) {
      double x = 0;
      if (const char* why = parseNumber(toks[1 + i], x))
        fail(file, line, std::string(kw) + " value " + squote(toks[1 + i]) + " " + why);
      c[i] = x;  // non-finite values are reported by the material check, naming the material
    }
    return c;
  };

  forEachLine(text, [&](int line, std::string_view raw) {
    tokenize(raw, toks);
    if (toks.empty()) return;
    const std::string_view kw = toks[0];
    if (kw == "newmtl") {
      if (toks.size() != 2)
        fail(file, line, toks.size() < 2 ? "newmtl without a material name"
                                         : "material names must not contain whitespace");
      auto it = set.byName.find(toks[1]);
      if (it != set.byName.end()) {
        const MtlMaterial& first = set.materials[it->second];
        fail(file, line, "material " + squote(toks[1]) + " is defined twice (first at " +
                             first.file + ":" + std::to_string(first.line) + ")");
      }
      MtlMaterial m;
      m.name = std::string(toks[1]);
      m.file = file;
      m.line = line;
      current = static_cast<int>(set.materials.size());
      set.byName.emplace(m.name, current);
      set.materials.push_back(std::move(m));
    } else if (kw == "Kd" || kw == "Ke") {
      if (current < 0) fail(file, line, std::string(kw) + " before any newmtl");
      MtlMaterial& m = set.materials[current];
      if (kw == "Kd") {
        m.kd = rgbValue(line, kw);
        m.kdLine = line;
      } else {
        m.ke = rgbValue(line, kw);
        m.keLine = line;
      }
    } else if (kw == "mtllib") {
      fail(file, line, "mtllib inside a material library (an MTL file cannot include another)");
    } else if (kw == "v" || kw == "f" || kw == "vn" || kw == "vt" || kw == "usemtl" || kw == "o" || kw == "g") {
      fail(file, line, "OBJ statement " + squote(kw) + " in a material library: is this an OBJ file?");
    }
    // Every other MTL statement (Ns, Ka, Ks, d, Tr, illum, Ni, map_*, ...) is accepted
    // and ignored: RadGather materials are purely diffuse.
  });

  for (size_t i = firstNew; i < set.materials.size(); ++i) {
    const MtlMaterial& m = set.materials[i];
    const std::string why = checkMaterialValues(m.kd, m.ke);
    if (!why.empty()) {
      const bool kdProblem = why.rfind("reflectance", 0) == 0;
      const int line = kdProblem ? (m.kdLine ? m.kdLine : m.line) : (m.keLine ? m.keLine : m.line);
      fail(file, line, "material " + squote(m.name) + ": " + why);
    }
  }
}


// ---------------------------------------------------------------------------------------
// OBJ pre-validation

struct PreFace {
  int line = 0;
  size_t first = 0;  ///< into ObjPre::indices
  int count = 0;
  int usemtl = -1;   ///< into ObjPre::usemtls, -1: no material
};

struct UseMtl {
  std::string name;
  int line = 0;
};

/// A positive index beyond the elements defined so far (a forward reference, legal for
/// absolute indices): checked against the final count at the end of the file.
struct ForwardRef {
  int line = 0;
  long index = 0;
  int kind = 0;  ///< 0 v, 1 vt, 2 vn
  std::string token;
};

struct ObjPre {
  std::vector<Vec3> vertices;
  std::vector<int> indices;  ///< resolved 0-based vertex indices of all faces, face after face
  std::vector<PreFace> faces;
  std::vector<UseMtl> usemtls;
  std::vector<ForwardRef> forward;
  std::optional<Camera> camera;
  MtlSet mtl;
  std::vector<std::string> mtlFiles;  ///< resolved paths already loaded
  long counts[3] = {0, 0, 0};         ///< v, vt, vn defined so far
};

const char* kindName(int k) { return k == 0 ? "vertex" : (k == 1 ? "texture coordinate" : "normal"); }

/// One index of a vertex reference ("3", "-1"), resolved to 0-based.
long resolveIndex(const std::string& file, int line, std::string_view part, std::string_view tok,
                  int kind, ObjPre& pre) {
  long idx = 0;
  if (!parseInt(part, idx))
    fail(file, line, "malformed vertex reference " + squote(tok) +
                         " (expected v, v/vt, v//vn or v/vt/vn with integer indices)");
  const long n = pre.counts[kind];
  if (idx == 0)
    fail(file, line, "vertex reference " + squote(tok) + ": " + kindName(kind) +
                         " index 0 is invalid (OBJ indices start at 1)");
  if (idx < 0) {
    if (n + idx < 0)
      fail(file, line, "vertex reference " + squote(tok) + ": relative " + kindName(kind) +
                           " index " + std::to_string(idx) + " is out of range (" +
                           std::to_string(n) + " defined before this line)");
    return n + idx;
  }
  if (idx > INT_MAX)
    fail(file, line, "vertex reference " + squote(tok) + ": " + kindName(kind) + " index " +
                         std::to_string(idx) + " is out of range");
  if (idx > n) pre.forward.push_back({line, idx, kind, std::string(tok)});
  return idx - 1;
}

/// A vertex reference of an f/l/p statement: v, v/vt, v//vn or v/vt/vn. Returns the vertex.
int parseVertexRef(const std::string& file, int line, std::string_view tok, ObjPre& pre) {
  std::string_view parts[3];
  int n = 0;
  size_t pos = 0;
  while (true) {
    const size_t slash = tok.find('/', pos);
    if (n == 3) fail(file, line, "malformed vertex reference " + squote(tok) + " (too many '/')");
    parts[n++] = tok.substr(pos, slash == std::string_view::npos ? std::string_view::npos : slash - pos);
    if (slash == std::string_view::npos) break;
    pos = slash + 1;
  }
  const long v = resolveIndex(file, line, parts[0], tok, 0, pre);
  if (n >= 2 && !(n == 3 && parts[1].empty())) resolveIndex(file, line, parts[1], tok, 1, pre);
  if (n == 3) resolveIndex(file, line, parts[2], tok, 2, pre);
  return static_cast<int>(v);
}

void loadMtllib(const std::string& objFile, int line, std::string_view name, ObjPre& pre) {
  fs::path p{std::string(name)};
  if (p.is_relative()) p = fs::path(objFile).parent_path() / p;
  const std::string resolved = p.lexically_normal().string();
  std::error_code ec;
  if (fs::equivalent(resolved, objFile, ec))
    fail(objFile, line, "mtllib " + squote(name) + " names this OBJ file itself, not a material library");
  for (const auto& f : pre.mtlFiles)
    if (f == resolved) return;  // the same library twice: load it once
  const std::string text = readFile(resolved, at(objFile, line), "material library ");
  pre.mtlFiles.push_back(resolved);
  parseMtl(resolved, text, pre.mtl);
}

/// One OBJ statement: its file and line, its keyword (toks[0]) and its n arguments.
struct ObjStatement {
  const std::string& file;
  int line;
  const std::vector<std::string_view>& toks;
  std::string_view kw() const { return toks[0]; }
  size_t args() const { return toks.size() - 1; }
  [[noreturn]] void fail(const std::string& message) const { detail::fail(file, line, message); }
};

std::string valueCount(size_t n) { return std::to_string(n) + (n == 1 ? " value" : " values"); }

/// A comment: "# radgather-camera ..." sets the camera, another "# radgather-..." is an error,
/// any other comment is ignored.
void cameraComment(const std::string& file, int line, std::string_view comment,
                   std::vector<std::string_view>& toks, ObjPre& pre) {
  tokenize(comment, toks);
  if (toks.empty()) return;
  if (toks[0] == "radgather-camera") {
    if (pre.camera) fail(file, line, "second radgather-camera line (the camera is already set)");
    pre.camera = parseCamera(file, line, toks);
  } else if (toks[0].substr(0, 10) == "radgather-") {
    fail(file, line, "unknown RadGather directive " + squote(toks[0]) +
                         " (the only one is 'radgather-camera')");
  }
}

/// "v x y z [r g b]": a vertex (colours are checked and not used by RadGather).
void vertexStatement(const ObjStatement& st, ObjPre& pre) {
  const size_t n = st.args();
  if (n != 3 && n != 6)
    st.fail("v needs 3 coordinates (optionally followed by 3 colour values), got " + valueCount(n));
  Vec3 p;
  for (int i = 0; i < 3; ++i) {
    p[i] = number(st.file, st.line, st.toks[1 + i], "coordinate");
    if (!(std::fabs(p[i]) <= kMaxCoordinate))
      st.fail("coordinate " + squote(st.toks[1 + i]) + " is too large: |x| must be at most 1e60 "
              "(areas and squared distances of larger scenes overflow double precision)");
  }
  for (size_t i = 4; i <= n; ++i) number(st.file, st.line, st.toks[i], "colour value");
  if (pre.counts[0] == INT_MAX) st.fail("too many vertices");
  pre.vertices.push_back(p);
  ++pre.counts[0];
}

/// "vn", "vt", "vp": lo to hi numbers, checked and not passed on.
void numbersStatement(const ObjStatement& st, size_t lo, size_t hi, const char* what, const char* expect) {
  const size_t n = st.args();
  if (n < lo || n > hi) st.fail(std::string(st.kw()) + " needs " + expect + ", got " + valueCount(n));
  for (size_t i = 1; i <= n; ++i) number(st.file, st.line, st.toks[i], what);
}

/// "f v1 v2 v3 ...": a face with the current usemtl.
void faceStatement(const ObjStatement& st, int currentMtl, ObjPre& pre) {
  const size_t n = st.args();
  if (n < 3) st.fail("face needs at least 3 vertices, got " + std::to_string(n));
  if (n > size_t(INT_MAX) - pre.indices.size()) st.fail("too many face vertices");
  PreFace f;
  f.line = st.line;
  f.first = pre.indices.size();
  f.count = static_cast<int>(n);
  f.usemtl = currentMtl;
  for (size_t i = 1; i <= n; ++i) pre.indices.push_back(parseVertexRef(st.file, st.line, st.toks[i], pre));
  pre.faces.push_back(f);
}

/// "l" and "p": lines and points carry no area; checked, not passed on.
void lineOrPointStatement(const ObjStatement& st, ObjPre& pre) {
  const bool isLine = st.kw() == "l";
  if (st.args() < (isLine ? 2u : 1u))
    st.fail(isLine ? "l needs at least 2 vertices" : "p needs at least 1 vertex");
  for (size_t i = 1; i <= st.args(); ++i) parseVertexRef(st.file, st.line, st.toks[i], pre);
}

/// "usemtl name": the material of the faces that follow (resolved at the end of the file).
void usemtlStatement(const ObjStatement& st, int& currentMtl, ObjPre& pre) {
  const size_t n = st.args();
  if (n != 1)
    st.fail(n == 0 ? "usemtl without a material name" : "material names must not contain whitespace");
  currentMtl = static_cast<int>(pre.usemtls.size());
  pre.usemtls.push_back({std::string(st.toks[1]), st.line});
}

/// "mtllib file ...": loads and checks each material library.
void mtllibStatement(const ObjStatement& st, ObjPre& pre) {
  if (st.args() == 0) st.fail("mtllib without a file name");
  for (size_t i = 1; i <= st.args(); ++i) loadMtllib(st.file, st.line, st.toks[i], pre);
}

/// One statement (not a comment), by keyword; an unknown keyword is an error.
void objStatement(const ObjStatement& st, int& currentMtl, ObjPre& pre) {
  const std::string_view kw = st.kw();
  if (kw == "v") {
    vertexStatement(st, pre);
  } else if (kw == "vn") {
    numbersStatement(st, 3, 3, "normal component", "3 numbers");
    ++pre.counts[2];
  } else if (kw == "vt") {
    numbersStatement(st, 1, 3, "texture coordinate", "1 to 3 numbers");
    ++pre.counts[1];
  } else if (kw == "vp") {
    numbersStatement(st, 1, 3, "parameter value", "1 to 3 numbers");  // not used, not passed on
  } else if (kw == "f") {
    faceStatement(st, currentMtl, pre);
  } else if (kw == "l" || kw == "p") {
    lineOrPointStatement(st, pre);
  } else if (kw == "o" || kw == "g") {
    // object and group names: accepted, not used
  } else if (kw == "s") {
    if (st.args() != 1) st.fail("s needs 1 value (a smoothing group number or 'off')");
  } else if (kw == "usemtl") {
    usemtlStatement(st, currentMtl, pre);
  } else if (kw == "mtllib") {
    mtllibStatement(st, pre);
  } else {
    st.fail("unknown keyword " + squote(kw));
  }
}

/// Forward references, once the whole file has defined its vertices, coordinates and normals.
void checkForwardRefs(const std::string& file, const ObjPre& pre) {
  for (const ForwardRef& r : pre.forward)
    if (r.index > pre.counts[r.kind])
      fail(file, r.line, "vertex reference " + squote(r.token) + ": " + kindName(r.kind) + " index " +
                             std::to_string(r.index) + " is out of range (" +
                             std::to_string(pre.counts[r.kind]) + " defined in the file)");
}

/// usemtl may precede the mtllib that defines the material: resolved at the end.
void checkUsemtls(const std::string& file, const ObjPre& pre) {
  for (const UseMtl& u : pre.usemtls)
    if (pre.mtl.byName.find(u.name) == pre.mtl.byName.end())
      fail(file, u.line, "unknown material " + squote(u.name) + " (not defined in " +
                             (pre.mtlFiles.empty() ? std::string("any material library: the file has no mtllib")
                                                   : "any material library") + ")");
}

void preValidateObj(const std::string& file, std::string_view text, ObjPre& pre) {
  std::vector<std::string_view> toks;
  int currentMtl = -1;
  forEachLine(text, [&](int line, std::string_view raw) {
    const size_t s = raw.find_first_not_of(" \t\r\v\f");
    if (s == std::string_view::npos) return;  // blank line
    if (raw[s] == '#') return cameraComment(file, line, raw.substr(s + 1), toks, pre);
    tokenize(raw, toks);
    if (!toks.empty()) objStatement(ObjStatement{file, line, toks}, currentMtl, pre);
  });
  checkForwardRefs(file, pre);
  checkUsemtls(file, pre);
  if (pre.faces.empty()) throw Error(file + ": empty scene: no faces");
}

}  // namespace

// ---------------------------------------------------------------------------------------

void validateScene(const Scene& scene) {
  const std::string src = scene.source.empty() ? std::string("scene") : scene.source;
  auto facePrefix = [&](size_t i) {
    const Face& f = scene.faces[i];
    if (f.sourceLine > 0 && !scene.source.empty())
      return at(scene.source, f.sourceLine) + "face " + std::to_string(i) + ": ";
    return src + ": face " + std::to_string(i) + ": ";
  };

  if (scene.faces.empty()) throw Error(src + ": empty scene: no faces");

  for (size_t i = 0; i < scene.vertices.size(); ++i)
    if (!isFinite(scene.vertices[i]))
      throw Error(src + ": vertex " + std::to_string(i) + " has a non-finite coordinate " +
                  fmt(scene.vertices[i]));
    else if (!(maxAbs(scene.vertices[i]) <= kMaxCoordinate))
      throw Error(src + ": vertex " + std::to_string(i) + " has a coordinate above 1e60 " + fmt(scene.vertices[i]) +
                  " (areas and squared distances would overflow double precision)");

  for (size_t i = 0; i < scene.materials.size(); ++i) {
    const Material& m = scene.materials[i];
    const std::string why = checkMaterialValues(m.reflectance, m.emission);
    if (!why.empty())
      throw Error(src + ": material " + squote(m.name) + " (index " + std::to_string(i) + "): " + why);
  }

  const size_t nv = scene.vertices.size(), nm = scene.materials.size();
  for (size_t i = 0; i < scene.faces.size(); ++i) {
    const Face& f = scene.faces[i];
    if (f.vertices.size() < 3)
      throw Error(facePrefix(i) + "has " + std::to_string(f.vertices.size()) +
                  " vertices; a face needs at least 3");
    for (int v : f.vertices)
      if (v < 0 || static_cast<size_t>(v) >= nv)
        throw Error(facePrefix(i) + "vertex index " + std::to_string(v) + " is out of range [0, " +
                    std::to_string(nv) + ")");
    if (f.material < 0 || static_cast<size_t>(f.material) >= nm)
      throw Error(facePrefix(i) + "material index " + std::to_string(f.material) +
                  " is out of range [0, " + std::to_string(nm) + ")");
  }

  if (scene.camera) {
    const std::string why = checkCamera(*scene.camera);
    if (!why.empty()) throw Error(src + ": camera: " + why);
  }
}

Scene loadObj(const std::string& path) {
  const std::string text = readFile(path, "", "");

  ObjPre pre;
  preValidateObj(path, text, pre);

  Scene scene;
  scene.source = path;
  scene.vertices = std::move(pre.vertices);
  scene.camera = pre.camera;
  for (const MtlMaterial& m : pre.mtl.materials) scene.materials.push_back({m.name, m.kd, m.ke});
  int defaultMaterial = -1;  // faces before any usemtl
  scene.faces.reserve(pre.faces.size());
  for (const PreFace& pf : pre.faces) {
    Face face;
    face.sourceLine = pf.line;
    face.vertices.assign(pre.indices.begin() + std::ptrdiff_t(pf.first),
                         pre.indices.begin() + std::ptrdiff_t(pf.first) + pf.count);
    if (pf.usemtl >= 0) {
      face.material = pre.mtl.byName.find(pre.usemtls[pf.usemtl].name)->second;
    } else {
      if (defaultMaterial < 0) {
        defaultMaterial = static_cast<int>(scene.materials.size());
        scene.materials.push_back({"default", RGB(0.73), RGB(0.0)});
      }
      face.material = defaultMaterial;
    }
    scene.faces.push_back(std::move(face));
  }

  validateScene(scene);
  return scene;
}

namespace {
struct SceneFormat {
  const char* extension;  ///< lower case, with the dot
  Scene (*load)(const std::string&);
};
const SceneFormat kFormats[] = {
    {".obj", loadObj},
    {".mgf", [](const std::string& path) { return loadMgf(path); }},
};
}  // namespace

Scene loadScene(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::string known;
  for (const SceneFormat& f : kFormats) {
    if (ext == f.extension) return f.load(path);
    known += (known.empty() ? "" : ", ") + std::string(f.extension);
  }
  throw Error(path + ": unknown scene format " + squote(ext.empty() ? std::string("(no extension)") : ext) +
              " (known: " + known + ")");
}

}  // namespace rg
