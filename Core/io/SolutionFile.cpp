#include "io/SolutionFile.h"
#include "Error.h"
#include "io/SolutionSchema.h"
#include "io/VtkXml.h"
#include "scene/ParseUtil.h"

#include <array>
#include <cctype>
#include <cmath>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

namespace rg {
namespace fs = std::filesystem;
namespace {

// ---- writing ------------------------------------------------------------------------------------

using vtkxml::Out;
constexpr int kDigits = 17;  // every double exactly

template <class Fn>
void array(std::ostream& o, const char* type, const char* name, int comps, size_t n, Fn value) {
  vtkxml::dataArray(o, type, name, comps, n, kDigits, value);
}

const char* const kHeader = vtkxml::kPolyDataHeader;
const char* const kFooter = vtkxml::kPolyDataFooter;

void writeHierarchy(const std::string& path, const RadiositySolution& s, const std::optional<Camera>& cam) {
  const auto& el = s.elements();
  size_t npts = 0;
  for (const auto& e : el) npts += size_t(e.poly.n);
  Out o(path);
  o.f << kHeader;
  if (cam) {
    o.f << "    <FieldData>\n";
    const Vec3* v[3] = {&cam->eye, &cam->target, &cam->up};
    const char* names[3] = {schema::kCameraEye, schema::kCameraTarget, schema::kCameraUp};
    for (int k = 0; k < 3; ++k) array(o.f, "Float64", names[k], 3, 1, [&](size_t, int c) { return (*v[k])[c]; });
    array(o.f, "Float64", schema::kCameraFovY, 1, 1, [&](size_t, int) { return cam->fovyDeg; });
    o.f << "    </FieldData>\n";
  }
  o.f << "    <Piece NumberOfPoints=\"" << npts << "\" NumberOfPolys=\"" << el.size() << "\">\n"
      << "      <Points>\n";
  std::vector<const Vec3*> pts;
  pts.reserve(npts);
  for (const auto& e : el)
    for (int k = 0; k < e.poly.n; ++k) pts.push_back(&e.poly.v[k]);
  array(o.f, "Float64", "Points", 3, pts.size(), [&](size_t i, int c) { return (*pts[i])[c]; });
  o.f << "      </Points>\n      <Polys>\n";
  array(o.f, "Int64", "connectivity", 1, npts, [&](size_t i, int) { return double(i); });
  std::vector<int64_t> offs;
  int64_t acc = 0;
  for (const auto& e : el) offs.push_back(acc += e.poly.n);
  array(o.f, "Int64", "offsets", 1, offs.size(), [&](size_t i, int) { return double(offs[i]); });
  o.f << "      </Polys>\n      <CellData Scalars=\"" << schema::kRadiosity << "\" Normals=\"" << schema::kNormals
      << "\">\n";
  const size_t n = el.size();
  array(o.f, "Int32", schema::kElementId, 1, n, [&](size_t i, int) { return double(i); });
  array(o.f, "Int32", schema::kParent, 1, n, [&](size_t i, int) { return el[i].parent; });
  array(o.f, "Int32", schema::kFirstChild, 1, n, [&](size_t i, int) { return el[i].firstChild; });
  array(o.f, "Int32", schema::kLevel, 1, n, [&](size_t i, int) { return el[i].level; });
  array(o.f, "Int32", schema::kPatchId, 1, n, [&](size_t i, int) { return el[i].patch; });
  array(o.f, "Int32", schema::kSourceFace, 1, n, [&](size_t i, int) { return s.patchSourceFace(el[i].patch); });
  array(o.f, "Float64", schema::kNormals, 3, n, [&](size_t i, int c) { return el[i].normal[c]; });
  array(o.f, "Float64", schema::kArea, 1, n, [&](size_t i, int) { return el[i].area; });
  array(o.f, "Float64", schema::kReflectance, 3, n, [&](size_t i, int c) { return el[i].rho[c]; });
  array(o.f, "Float64", schema::kEmission, 3, n, [&](size_t i, int c) { return el[i].Le[c]; });
  array(o.f, "Float64", schema::kRadiance, 3, n, [&](size_t i, int c) { return el[i].L[c]; });
  array(o.f, "Float64", schema::kIrradiance, 3, n, [&](size_t i, int c) { return el[i].Lin[c]; });
  array(o.f, "Float64", schema::kRadiosity, 3, n, [&](size_t i, int c) { return kPi * el[i].L[c]; });
  if (s.clustered()) array(o.f, "Float64", schema::kExposure, 1, n, [&](size_t i, int) { return s.exposure(el[i].patch); });
  o.f << "      </CellData>\n" << kFooter;
  o.done();
}

void writeLinks(const std::string& path, const RadiositySolution& s) {
  const auto& ln = s.links();
  Out o(path);
  o.f << kHeader << "    <Piece NumberOfPoints=\"" << 2 * ln.size() << "\" NumberOfLines=\"" << ln.size() << "\">\n"
      << "      <Points>\n";
  array(o.f, "Float64", "Points", 3, 2 * ln.size(), [&](size_t i, int c) {
    const Link& l = ln[i / 2];
    return (i % 2 == 0 ? s.sourceCentroid(l.receiver) : s.sourceCentroid(l.source))[c];
  });
  o.f << "      </Points>\n      <Lines>\n";
  array(o.f, "Int64", "connectivity", 1, 2 * ln.size(), [&](size_t i, int) { return double(i); });
  array(o.f, "Int64", "offsets", 1, ln.size(), [&](size_t i, int) { return double(2 * i + 2); });
  o.f << "      </Lines>\n      <CellData>\n";
  const size_t m = ln.size();
  array(o.f, "Float64", schema::kFormFactor, 1, m, [&](size_t i, int) { return ln[i].F; });
  array(o.f, "Float32", schema::kFormFactorSpread, 1, m, [&](size_t i, int) { return ln[i].Fspread; });
  array(o.f, "Float32", schema::kVisibility, 1, m, [&](size_t i, int) { return ln[i].vis; });
  array(o.f, "UInt8", schema::kVisClass, 1, m, [&](size_t i, int) { return int(ln[i].cls); });
  array(o.f, "UInt8", schema::kRays, 1, m, [&](size_t i, int) { return int(ln[i].rays); });
  array(o.f, "Int32", schema::kReceiver, 1, m, [&](size_t i, int) { return ln[i].receiver; });
  array(o.f, "Int32", schema::kSource, 1, m, [&](size_t i, int) { return ln[i].source; });
  o.f << "      </CellData>\n" << kFooter;
  o.done();
}

// ---- reading (our own ascii files) ---------------------------------------------------------------

// The scene reader's file reading (a missing file, a directory, a device or a pipe is an I/O error).
std::string slurp(const std::string& path) { return detail::readFile(path, "", ""); }

std::string attribute(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const size_t a = tag.find(key);
  if (a == std::string::npos) return {};
  const size_t b = tag.find('"', a + key.size());
  return b == std::string::npos ? std::string() : tag.substr(a + key.size(), b - a - key.size());
}

struct ArrayData {
  int comps = 1;
  std::string type;  ///< the DataArray's declared type (Float64, Int32, ...)
  std::vector<double> v;
};

// The arrays that hold indices, counts or classes: they must be declared with an integer type and
// hold integers that fit an int32 (the reader casts them to int). Every other array holds reals.
bool integral(const std::string& name) {
  for (const char* n : {"connectivity", "offsets", schema::kElementId, schema::kParent, schema::kFirstChild,
                        schema::kLevel, schema::kPatchId, schema::kSourceFace, schema::kVisClass, schema::kRays,
                        schema::kReceiver, schema::kSource})
    if (name == n) return true;
  return false;
}
bool integerType(const std::string& t) {
  for (const char* n : {"Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64"})
    if (t == n) return true;
  return false;
}

// Every ascii DataArray of the file, by name (Points, connectivity, offsets and the cell data).
std::map<std::string, ArrayData> readArrays(const std::string& path) {
  const std::string text = slurp(path);
  if (text.find("<VTKFile type=\"PolyData\"") == std::string::npos)
    throw Error(path + ": not a VTK XML PolyData file");
  std::map<std::string, ArrayData> out;
  size_t pos = 0;
  while ((pos = text.find("<DataArray", pos)) != std::string::npos) {
    const size_t end = text.find('>', pos);
    if (end == std::string::npos) throw Error(path + ": truncated DataArray tag");
    const std::string tag = text.substr(pos, end - pos);
    if (attribute(tag, "format") != "ascii")
      throw Error(path + ": DataArray '" + attribute(tag, "Name") + "' is not ascii (only the files "
                  "radgather writes can be read here; VTK reads the others)");
    const size_t close = text.find("</DataArray>", end);
    if (close == std::string::npos) throw Error(path + ": DataArray without its end tag");
    ArrayData a;
    const std::string name = attribute(tag, "Name");
    const std::string what = path + ": DataArray " + detail::squote(name);
    const std::string nc = attribute(tag, "NumberOfComponents");
    a.comps = nc.empty() ? 1 : (nc.size() <= 2 && std::isdigit(static_cast<unsigned char>(nc[0]))) ? std::atoi(nc.c_str()) : 0;
    a.type = attribute(tag, "type");
    const bool wantInt = integral(name);
    if (wantInt ? !integerType(a.type) : (a.type != "Float32" && a.type != "Float64"))
      throw Error(what + " has type " + detail::squote(a.type) + "; radgather writes it as " +
                  (wantInt ? "an integer type" : "Float32 or Float64"));
    const char* p = text.c_str() + end + 1;
    const char* q = text.c_str() + close;
    while (p < q) {
      if (std::isspace(static_cast<unsigned char>(*p))) {
        ++p;
        continue;
      }
      const char* t = p;
      while (t < q && !std::isspace(static_cast<unsigned char>(*t))) ++t;
      char* next = nullptr;
      const double x = std::strtod(p, &next);  // stops at the token's end: a space or the end tag's '<'
      if (next != t || !std::isfinite(x))
        throw Error(what + " holds " + detail::squote(std::string_view(p, size_t(t - p))) + ", which is not a finite number");
      if (wantInt && !(x == std::floor(x) && x >= -2147483648.0 && x <= 2147483647.0))
        throw Error(what + " holds " + detail::squote(std::string_view(p, size_t(t - p))) + ", which is not an int32 integer");
      a.v.push_back(x);
      p = t;
    }
    if (a.comps < 1 || a.v.size() % size_t(a.comps) != 0)
      throw Error(what + " has a partial tuple");
    out[name] = std::move(a);
    pos = close;
  }
  return out;
}

// The array `name` with `comps` components; need() also checks its tuple count.
const ArrayData& get(const std::map<std::string, ArrayData>& m, const std::string& path, const char* name,
                     int comps) {
  auto it = m.find(name);
  if (it == m.end()) throw Error(path + ": no array '" + name + "'");
  if (it->second.comps != comps) throw Error(path + ": array '" + std::string(name) + "' has the wrong size");
  return it->second;
}
const ArrayData& need(const std::map<std::string, ArrayData>& m, const std::string& path, const char* name,
                      int comps, size_t n) {
  const ArrayData& a = get(m, path, name, comps);
  if (a.v.size() != size_t(comps) * n) throw Error(path + ": array '" + std::string(name) + "' has the wrong size");
  return a;
}

// Value i of an integer array (stored as doubles): it must be an integer in [lo, hi].
long long integer(const std::string& path, const char* name, const std::vector<double>& v, size_t i,
                  long long lo, long long hi) {
  const double x = v[i];
  if (!(x >= double(lo) && x <= double(hi) && x == std::floor(x))) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    throw Error(path + ": array '" + name + "' value " + std::to_string(i) + " is " + buf +
                ", not an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return static_cast<long long>(x);
}
int intValue(const std::string& path, const char* name, const std::vector<double>& v, size_t i) {
  return int(integer(path, name, v, i, INT_MIN, INT_MAX));
}

} // namespace

void writeSolution(const std::string& path, const RadiositySolution& s, const std::optional<Camera>& camera) {
  const fs::path p(path);
  const std::string stem = p.stem().string();
  const fs::path dir = p.parent_path();
  const std::string h = stem + schema::kHierarchyFileSuffix, l = stem + schema::kLinksFileSuffix;
  writeHierarchy((dir / h).string(), s, camera);
  writeLinks((dir / l).string(), s);
  Out o(path);
  o.f << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"vtkMultiBlockDataSet\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
         "  <vtkMultiBlockDataSet>\n"
      << "    <DataSet index=\"0\" name=\"" << schema::kHierarchyBlock << "\" file=\"" << h << "\"/>\n"
      << "    <DataSet index=\"1\" name=\"" << schema::kLinksBlock << "\" file=\"" << l << "\"/>\n"
      << "  </vtkMultiBlockDataSet>\n</VTKFile>\n";
  o.done();
}

PatchMesh meshOfElements(const std::vector<Element>& el, const std::vector<int>& sourceFace) {
  PatchMesh mesh;
  MaterialInterner material(mesh.materials);
  for (size_t i = 0; i < el.size() && el[i].parent < 0; ++i) {
    const Element& e = el[i];
    if (e.patch != int(i))
      throw Error("solution: level-0 element " + std::to_string(i) + " has PatchId " + std::to_string(e.patch));
    Patch p;
    p.poly = e.poly;
    p.normal = e.normal;
    p.area = e.area;
    p.sourceFace = i < sourceFace.size() ? sourceFace[i] : int(i);
    p.material = material(e.rho, e.Le);
    for (int k = 0; k < p.poly.n; ++k) mesh.bounds.extend(p.poly.v[k]);
    mesh.patches.push_back(p);
  }
  if (mesh.patches.empty()) throw Error("solution: no patches (no element without a parent comes first)");
  mesh.report.patches = int(mesh.patches.size());
  return mesh;
}

LoadedSolution readSolution(const std::string& path) {
  const std::string vtm = slurp(path);
  auto fileOf = [&](const char* block) {
    const size_t a = vtm.find(std::string("name=\"") + block + "\"");
    if (a == std::string::npos) throw Error(path + ": no " + block + " block");
    const size_t s = vtm.rfind("<DataSet", a);
    const size_t e = vtm.find('>', a);
    if (s == std::string::npos || e == std::string::npos)
      throw Error(path + ": the " + std::string(block) + " block is not in a complete <DataSet ...> tag");
    const std::string f = attribute(vtm.substr(s, e - s), "file");
    if (f.empty()) throw Error(path + ": the " + std::string(block) + " block names no file");
    return (fs::path(path).parent_path() / f).string();
  };
  const std::string hp = fileOf(schema::kHierarchyBlock), lp = fileOf(schema::kLinksBlock);
  const auto H = readArrays(hp);
  const ArrayData& off = get(H, hp, "offsets", 1);
  const size_t n = off.v.size();
  const ArrayData& pts = get(H, hp, "Points", 3);
  const ArrayData& conn = get(H, hp, "connectivity", 1);
  const auto& par = need(H, hp, schema::kParent, 1, n).v;
  const auto& fc = need(H, hp, schema::kFirstChild, 1, n).v;
  const auto& lev = need(H, hp, schema::kLevel, 1, n).v;
  const auto& pid = need(H, hp, schema::kPatchId, 1, n).v;
  const auto& sf = need(H, hp, schema::kSourceFace, 1, n).v;
  const auto& nrm = need(H, hp, schema::kNormals, 3, n).v;
  const auto& area = need(H, hp, schema::kArea, 1, n).v;
  const auto& rho = need(H, hp, schema::kReflectance, 3, n).v;
  const auto& le = need(H, hp, schema::kEmission, 3, n).v;
  const auto& L = need(H, hp, schema::kRadiance, 3, n).v;
  const auto& Lin = need(H, hp, schema::kIrradiance, 3, n).v;
  std::vector<Element> el(n);
  std::vector<int> sourceFace(n);
  size_t start = 0;
  for (size_t i = 0; i < n; ++i) {
    const size_t stop = size_t(integer(hp, "offsets", off.v, i, 0, (long long)conn.v.size()));
    if (stop < start || stop > conn.v.size() || stop - start < 3 || stop - start > 4)
      throw Error(hp + ": cell " + std::to_string(i) + " is not a triangle or quad");
    Element& e = el[i];
    e.poly.n = int(stop - start);
    for (int k = 0; k < e.poly.n; ++k) {
      const size_t v = size_t(integer(hp, "connectivity", conn.v, start + size_t(k), 0, LLONG_MAX / 2));
      if (v >= pts.v.size() / 3) throw Error(hp + ": cell " + std::to_string(i) + " names a missing point");
      e.poly.v[k] = Vec3(pts.v[3 * v], pts.v[3 * v + 1], pts.v[3 * v + 2]);
    }
    start = stop;
    e.parent = intValue(hp, schema::kParent, par, i);
    e.firstChild = intValue(hp, schema::kFirstChild, fc, i);
    e.level = intValue(hp, schema::kLevel, lev, i);
    e.patch = intValue(hp, schema::kPatchId, pid, i);
    e.normal = Vec3(nrm[3 * i], nrm[3 * i + 1], nrm[3 * i + 2]);
    e.area = area[i];
    for (int c = 0; c < 3; ++c) {
      e.rho[c] = rho[3 * i + c];
      e.Le[c] = le[3 * i + c];
      e.L[c] = L[3 * i + c];
      e.Lin[c] = Lin[3 * i + c];
    }
    sourceFace[i] = intValue(hp, schema::kSourceFace, sf, i);
  }
  const auto K = readArrays(lp);
  const size_t m = get(K, lp, schema::kFormFactor, 1).v.size();
  const auto& F = need(K, lp, schema::kFormFactor, 1, m).v;
  const auto& spread = need(K, lp, schema::kFormFactorSpread, 1, m).v;
  const auto& vis = need(K, lp, schema::kVisibility, 1, m).v;
  const auto& cls = need(K, lp, schema::kVisClass, 1, m).v;
  const auto& rays = need(K, lp, schema::kRays, 1, m).v;
  const auto& rec = need(K, lp, schema::kReceiver, 1, m).v;
  const auto& src = need(K, lp, schema::kSource, 1, m).v;
  std::vector<Link> links(m);
  for (size_t i = 0; i < m; ++i) {
    Link& l = links[i];
    l.receiver = intValue(lp, schema::kReceiver, rec, i);
    l.source = intValue(lp, schema::kSource, src, i);
    l.F = F[i];
    l.Fspread = float(spread[i]);
    l.vis = float(vis[i]);
    if (!(cls[i] >= 0 && cls[i] <= 2)) throw Error(lp + ": link " + std::to_string(i) + " has a bad VisClass");
    l.cls = VisClass(int(cls[i]));
    l.rays = uint8_t(integer(lp, schema::kRays, rays, i, 0, 255));
  }
  LoadedSolution out;
  if (H.count(schema::kCameraEye) && H.count(schema::kCameraTarget) && H.count(schema::kCameraUp) && H.count(schema::kCameraFovY)) {
    const auto& e = need(H, hp, schema::kCameraEye, 3, 1).v;
    const auto& t = need(H, hp, schema::kCameraTarget, 3, 1).v;
    const auto& u = need(H, hp, schema::kCameraUp, 3, 1).v;
    Camera c;
    c.eye = Vec3(e[0], e[1], e[2]);
    c.target = Vec3(t[0], t[1], t[2]);
    c.up = Vec3(u[0], u[1], u[2]);
    c.fovyDeg = need(H, hp, schema::kCameraFovY, 1, 1).v[0];
    out.camera = c;
  }
  out.mesh = std::make_unique<PatchMesh>(meshOfElements(el, sourceFace));
  std::vector<double> exposure;
  if (H.count(schema::kExposure)) {
    const auto& ex = need(H, hp, schema::kExposure, 1, n).v;
    for (size_t i = 0; i < n; ++i)
      if (el[i].parent < 0) exposure.push_back(ex[i]);
  }
  out.solution = std::make_unique<RadiositySolution>(
      RadiositySolution::restore(*out.mesh, std::move(el), std::move(links), std::move(exposure)));
  return out;
}

} // namespace rg
