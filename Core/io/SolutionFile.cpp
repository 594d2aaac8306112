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
#include <limits>
#include <map>
#include <sstream>
#include <vector>

namespace rg {
namespace fs = std::filesystem;
namespace {

// ---- writing ------------------------------------------------------------------------------------

using vtkxml::Out;
constexpr int kDigits = 17;  // every double exactly

// Each array in the raw appended block (SolutionFormat::Binary) or inline as ascii.
struct ArrayOut {
  std::ostream& o;
  bool binary;
  vtkxml::Appended block;
  template <class T, class Fn>
  void add(const char* name, int comps, size_t n, Fn value) {
    if (binary) {
      block.declare<T>(o, name, comps, n, value);
    } else {
      vtkxml::dataArray(o, vtkxml::typeName<T>(), name, comps, n, kDigits,
                        [&](size_t i, int c) { return static_cast<T>(value(i, c)); });
    }
  }
  void close() {
    o << vtkxml::kPolyDataClose;
    if (binary) block.finish(o);
    o << vtkxml::kFileClose;
  }
};

template <class Fn>
void asciiArray(std::ostream& o, const char* type, const char* name, int comps, size_t n, Fn value) {
  vtkxml::dataArray(o, type, name, comps, n, kDigits, value);
}

void writeHierarchy(const std::string& path, const RadiositySolution& s, const std::optional<Camera>& cam, bool binary) {
  const auto& el = s.elements();
  size_t npts = 0;
  for (const auto& e : el) npts += size_t(e.poly.n);
  Out o(path);
  o.f << vtkxml::kPolyDataHeader;
  if (cam) {
    o.f << "    <FieldData>\n";
    const Vec3* v[3] = {&cam->eye, &cam->target, &cam->up};
    const char* names[3] = {schema::kCameraEye, schema::kCameraTarget, schema::kCameraUp};
    for (int k = 0; k < 3; ++k) asciiArray(o.f, "Float64", names[k], 3, 1, [&](size_t, int c) { return (*v[k])[c]; });
    asciiArray(o.f, "Float64", schema::kCameraFovY, 1, 1, [&](size_t, int) { return cam->fovyDeg; });
    o.f << "    </FieldData>\n";
  }
  o.f << "    <Piece NumberOfPoints=\"" << npts << "\" NumberOfPolys=\"" << el.size() << "\">\n"
      << "      <Points>\n";
  ArrayOut a{o.f, binary, {}};
  std::vector<const Vec3*> pts;
  pts.reserve(npts);
  for (const auto& e : el)
    for (int k = 0; k < e.poly.n; ++k) pts.push_back(&e.poly.v[k]);
  a.add<double>("Points", 3, pts.size(), [&](size_t i, int c) { return (*pts[i])[c]; });
  o.f << "      </Points>\n      <Polys>\n";
  a.add<int64_t>("connectivity", 1, npts, [](size_t i, int) { return int64_t(i); });
  std::vector<int64_t> offs;
  int64_t acc = 0;
  for (const auto& e : el) offs.push_back(acc += e.poly.n);
  a.add<int64_t>("offsets", 1, offs.size(), [&](size_t i, int) { return offs[i]; });
  o.f << "      </Polys>\n      <CellData Scalars=\"" << schema::kRadiosity << "\" Normals=\"" << schema::kNormals
      << "\">\n";
  const size_t n = el.size();
  a.add<int32_t>(schema::kElementId, 1, n, [](size_t i, int) { return int32_t(i); });
  a.add<int32_t>(schema::kParent, 1, n, [&](size_t i, int) { return el[i].parent; });
  a.add<int32_t>(schema::kFirstChild, 1, n, [&](size_t i, int) { return el[i].firstChild; });
  a.add<int32_t>(schema::kLevel, 1, n, [&](size_t i, int) { return el[i].level; });
  a.add<int32_t>(schema::kPatchId, 1, n, [&](size_t i, int) { return el[i].patch; });
  a.add<int32_t>(schema::kSourceFace, 1, n, [&](size_t i, int) { return s.patchSourceFace(el[i].patch); });
  a.add<double>(schema::kNormals, 3, n, [&](size_t i, int c) { return el[i].normal[c]; });
  a.add<double>(schema::kArea, 1, n, [&](size_t i, int) { return el[i].area; });
  a.add<double>(schema::kReflectance, 3, n, [&](size_t i, int c) { return el[i].rho[c]; });
  a.add<double>(schema::kEmission, 3, n, [&](size_t i, int c) { return el[i].Le[c]; });
  a.add<double>(schema::kRadiance, 3, n, [&](size_t i, int c) { return el[i].L[c]; });
  a.add<double>(schema::kIrradiance, 3, n, [&](size_t i, int c) { return el[i].Lin[c]; });
  a.add<double>(schema::kRadiosity, 3, n, [&](size_t i, int c) { return kPi * el[i].L[c]; });
  if (s.clustered()) a.add<double>(schema::kExposure, 1, n, [&](size_t i, int) { return s.exposure(el[i].patch); });
  o.f << "      </CellData>\n";
  a.close();
  o.done();
}

void writeLinks(const std::string& path, const RadiositySolution& s, bool binary) {
  const auto& ln = s.links();
  Out o(path);
  o.f << vtkxml::kPolyDataHeader << "    <Piece NumberOfPoints=\"" << 2 * ln.size() << "\" NumberOfLines=\"" << ln.size()
      << "\">\n      <Points>\n";
  ArrayOut a{o.f, binary, {}};
  // The endpoints are for drawing the links (the reader does not use them): single precision.
  a.add<float>("Points", 3, 2 * ln.size(), [&](size_t i, int c) {
    const Link& l = ln[i / 2];
    return float((i % 2 == 0 ? s.sourceCentroid(l.receiver) : s.sourceCentroid(l.source))[c]);
  });
  o.f << "      </Points>\n      <Lines>\n";
  if (2 * ln.size() <= size_t(INT32_MAX)) {
    a.add<int32_t>("connectivity", 1, 2 * ln.size(), [](size_t i, int) { return int32_t(i); });
    a.add<int32_t>("offsets", 1, ln.size(), [](size_t i, int) { return int32_t(2 * i + 2); });
  } else {
    a.add<int64_t>("connectivity", 1, 2 * ln.size(), [](size_t i, int) { return int64_t(i); });
    a.add<int64_t>("offsets", 1, ln.size(), [](size_t i, int) { return int64_t(2 * i + 2); });
  }
  o.f << "      </Lines>\n      <CellData>\n";
  const size_t m = ln.size();
  a.add<double>(schema::kFormFactor, 1, m, [&](size_t i, int) { return ln[i].F; });
  a.add<float>(schema::kFormFactorSpread, 1, m, [&](size_t i, int) { return ln[i].Fspread; });
  a.add<float>(schema::kVisibility, 1, m, [&](size_t i, int) { return ln[i].vis; });
  a.add<uint8_t>(schema::kVisClass, 1, m, [&](size_t i, int) { return uint8_t(ln[i].cls); });
  a.add<uint8_t>(schema::kRays, 1, m, [&](size_t i, int) { return ln[i].rays; });
  a.add<int32_t>(schema::kReceiver, 1, m, [&](size_t i, int) { return ln[i].receiver; });
  a.add<int32_t>(schema::kSource, 1, m, [&](size_t i, int) { return ln[i].source; });
  o.f << "      </CellData>\n";
  a.close();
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

size_t typeSize(const std::string& t) {
  if (t == "Int8" || t == "UInt8") return 1;
  if (t == "Int16" || t == "UInt16") return 2;
  if (t == "Int32" || t == "UInt32" || t == "Float32") return 4;
  if (t == "Int64" || t == "UInt64" || t == "Float64") return 8;
  return 0;
}

// The reader of one value of type t (little-endian, as the file declares and the writer
// checks), as a double: chosen once per array, not per value.
using Decoder = double (*)(const unsigned char*);
template <class T>
double decodeAs(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return double(v);
}
Decoder decoderFor(const std::string& t) {
  if (t == "Float64") return decodeAs<double>;
  if (t == "Float32") return decodeAs<float>;
  if (t == "Int32") return decodeAs<int32_t>;
  if (t == "UInt8") return decodeAs<uint8_t>;
  if (t == "Int64") return decodeAs<int64_t>;
  if (t == "UInt32") return decodeAs<uint32_t>;
  if (t == "Int8") return decodeAs<int8_t>;
  if (t == "Int16") return decodeAs<int16_t>;
  if (t == "UInt16") return decodeAs<uint16_t>;
  return decodeAs<uint64_t>;
}

// The DataArrays of one of our .vtp files, by name (Points, connectivity, offsets, the cell and
// field data): inline ascii ones are parsed when the file is opened, those in the raw appended
// block (what radgather writes) are read from the file when asked for, one at a time, so that a
// links file of 17 M links never sits in memory whole.
class ArrayFile {
public:
  explicit ArrayFile(const std::string& path) : path_(path), f_(detail::openForReading(path, "", "")) {
    try {
      open();
    } catch (...) {
      std::fclose(f_);
      throw;
    }
  }
  ~ArrayFile() { std::fclose(f_); }
  ArrayFile(const ArrayFile&) = delete;
  ArrayFile& operator=(const ArrayFile&) = delete;

  bool has(const std::string& name) const { return arrays_.count(name) > 0; }
  /// The array `name` with `comps` components.
  const ArrayData& get(const char* name, int comps) {
    auto it = arrays_.find(name);
    if (it == arrays_.end()) throw Error(path_ + ": no array '" + name + "'");
    Entry& e = it->second;
    if (e.data.comps != comps) throw Error(path_ + ": array '" + std::string(name) + "' has the wrong size");
    if (e.appended && !e.loaded) load(name, e);
    return e.data;
  }
  /// get(), with its tuple count checked.
  const ArrayData& need(const char* name, int comps, size_t n) {
    const ArrayData& a = get(name, comps);
    if (a.v.size() != size_t(comps) * n) throw Error(path_ + ": array '" + std::string(name) + "' has the wrong size");
    return a;
  }
  /// Frees an appended array's values (read again if asked for again).
  void drop(const char* name) {
    auto it = arrays_.find(name);
    if (it == arrays_.end() || !it->second.appended) return;
    std::vector<double>().swap(it->second.data.v);
    it->second.loaded = false;
  }

private:
  struct Entry {
    ArrayData data;
    bool appended = false, loaded = false;
    uint64_t offset = 0;
  };

  void open() {
    // The XML up to the appended block's '_' (or all of an ascii file).
    std::string text;
    char buf[1 << 16];
    size_t got;
    size_t block = std::string::npos, underscore = std::string::npos;
    while ((got = std::fread(buf, 1, sizeof buf, f_)) > 0) {
      const size_t from = text.size() > 16 ? text.size() - 16 : 0;
      text.append(buf, got);
      if (block == std::string::npos) block = text.find("<AppendedData", from);
      if (block != std::string::npos) {
        underscore = text.find('_', block);
        if (underscore != std::string::npos) break;
      }
    }
    if (std::ferror(f_)) throw Error("cannot read '" + path_ + "'", ErrorKind::IO);
    if (text.find("<VTKFile type=\"PolyData\"") == std::string::npos)
      throw Error(path_ + ": not a VTK XML PolyData file");
    if (block != std::string::npos) {
      if (underscore == std::string::npos) throw Error(path_ + ": truncated: its appended data block has no start");
      const size_t tagEnd = text.find('>', block);
      if (tagEnd == std::string::npos || tagEnd > underscore || attribute(text.substr(block, tagEnd - block), "encoding") != "raw")
        throw Error(path_ + ": the appended data is not raw (only the files radgather writes can be read here; VTK reads the others)");
      const size_t head = text.find("<VTKFile");
      const std::string vtk = text.substr(head, text.find('>', head) - head);
      if (attribute(vtk, "header_type") != "UInt64" || attribute(vtk, "byte_order") != "LittleEndian")
        throw Error(path_ + ": appended data that is not little-endian with UInt64 sizes (radgather writes those)");
      dataStart_ = uint64_t(underscore) + 1;
      if (std::fseek(f_, 0, SEEK_END) != 0) throw Error("cannot read '" + path_ + "'", ErrorKind::IO);
      const long size = std::ftell(f_);
      if (size < 0) throw Error("cannot read '" + path_ + "'", ErrorKind::IO);
      fileSize_ = uint64_t(size);
      text.resize(block);
    }
    parseTags(text);
    // Every appended array within the file, the ones the reader does not use too: a file cut
    // short is an error even where it only loses the derived arrays.
    for (auto& [name, e] : arrays_)
      if (e.appended) extent(name, e);
  }

  // The byte count of an appended array, checked against the file; leaves the file at its values.
  uint64_t extent(const std::string& name, const Entry& e) {
    const std::string what = path_ + ": DataArray " + detail::squote(name);
    uint64_t bytes = 0;
    const uint64_t at = dataStart_ + e.offset;
    if (e.offset > fileSize_ || at + sizeof bytes > fileSize_ || std::fseek(f_, long(at), SEEK_SET) != 0 ||
        std::fread(&bytes, sizeof bytes, 1, f_) != 1)
      throw Error(what + ": its data lies past the end of the file (truncated?)");
    if (bytes > fileSize_ - at - sizeof bytes) throw Error(what + ": its data runs past the end of the file (truncated?)");
    const size_t size = typeSize(e.data.type);
    if (size == 0 || bytes % (size * size_t(e.data.comps)) != 0) throw Error(what + " has a partial tuple");
    return bytes;
  }

  void parseTags(const std::string& text) {
    size_t pos = 0;
    while ((pos = text.find("<DataArray", pos)) != std::string::npos) {
      const size_t end = text.find('>', pos);
      if (end == std::string::npos) throw Error(path_ + ": truncated DataArray tag");
      const std::string tag = text.substr(pos, end - pos);
      Entry e;
      ArrayData& a = e.data;
      const std::string name = attribute(tag, "Name");
      const std::string what = path_ + ": DataArray " + detail::squote(name);
      const std::string nc = attribute(tag, "NumberOfComponents");
      a.comps = nc.empty() ? 1 : (nc.size() <= 2 && std::isdigit(static_cast<unsigned char>(nc[0]))) ? std::atoi(nc.c_str()) : 0;
      a.type = attribute(tag, "type");
      const bool wantInt = integral(name);
      if (wantInt ? !integerType(a.type) : (a.type != "Float32" && a.type != "Float64"))
        throw Error(what + " has type " + detail::squote(a.type) + "; radgather writes it as " +
                    (wantInt ? "an integer type" : "Float32 or Float64"));
      if (a.comps < 1) throw Error(what + " has a partial tuple");
      const std::string format = attribute(tag, "format");
      if (format == "appended" && dataStart_ > 0) {
        const std::string off = attribute(tag, "offset");
        if (off.empty() || off.size() > 19 || off.find_first_not_of("0123456789") != std::string::npos)
          throw Error(what + " has no valid offset");
        e.appended = true;
        e.offset = std::stoull(off);
        arrays_[name] = std::move(e);
        pos = end;
        continue;
      }
      if (format != "ascii")
        throw Error(what + " is neither ascii nor in a raw appended block (only the files radgather writes can be "
                    "read here; VTK reads the others)");
      const size_t close = text.find("</DataArray>", end);
      if (close == std::string::npos) throw Error(path_ + ": DataArray without its end tag");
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
        checkInteger(what, wantInt, x, std::string_view(p, size_t(t - p)));
        a.v.push_back(x);
        p = t;
      }
      if (a.v.size() % size_t(a.comps) != 0) throw Error(what + " has a partial tuple");
      arrays_[name] = std::move(e);
      pos = close;
    }
  }

  static void checkInteger(const std::string& what, bool wantInt, double x, std::string_view token) {
    if (wantInt && !(x == std::floor(x) && x >= -2147483648.0 && x <= 2147483647.0))
      throw Error(what + " holds " + detail::squote(token) + ", which is not an int32 integer");
  }

  void load(const std::string& name, Entry& e) {
    ArrayData& a = e.data;
    const std::string what = path_ + ": DataArray " + detail::squote(name);
    const size_t size = typeSize(a.type);
    const uint64_t bytes = extent(name, e);
    const bool wantInt = integral(name);
    const Decoder decode = decoderFor(a.type);
    const size_t count = size_t(bytes / size);
    a.v.clear();
    a.v.reserve(count);
    std::vector<unsigned char> buf(size_t(1) << 16);
    size_t done = 0;
    while (done < count) {
      const size_t chunk = std::min(count - done, buf.size() / size);
      if (std::fread(buf.data(), size, chunk, f_) != chunk) throw Error("cannot read '" + path_ + "'", ErrorKind::IO);
      for (size_t k = 0; k < chunk; ++k) {
        const double x = decode(buf.data() + k * size);
        if (!std::isfinite(x)) {
          char tok[40];
          std::snprintf(tok, sizeof tok, "%g", x);
          throw Error(what + " holds " + detail::squote(tok) + " (value " + std::to_string(done + k) +
                      "), which is not a finite number");
        }
        if (wantInt && !(x >= -2147483648.0 && x <= 2147483647.0)) {
          char tok[40];
          std::snprintf(tok, sizeof tok, "%.17g", x);
          checkInteger(what, true, x, tok);
        }
        a.v.push_back(x);
      }
      done += chunk;
    }
    e.loaded = true;
  }

  std::string path_;
  std::FILE* f_;
  uint64_t dataStart_ = 0, fileSize_ = 0;
  std::map<std::string, Entry> arrays_;
};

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

void writeSolution(const std::string& path, const RadiositySolution& s, const std::optional<Camera>& camera,
                   SolutionFormat format) {
  const bool binary = format == SolutionFormat::Binary;
  const fs::path p(path);
  const std::string stem = p.stem().string();
  const fs::path dir = p.parent_path();
  const std::string h = stem + schema::kHierarchyFileSuffix, l = stem + schema::kLinksFileSuffix;
  writeHierarchy((dir / h).string(), s, camera, binary);
  writeLinks((dir / l).string(), s, binary);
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
  ArrayFile H(hp);
  const ArrayData& off = H.get("offsets", 1);
  const size_t n = off.v.size();
  const ArrayData& pts = H.get("Points", 3);
  const ArrayData& conn = H.get("connectivity", 1);
  const auto& par = H.need(schema::kParent, 1, n).v;
  const auto& fc = H.need(schema::kFirstChild, 1, n).v;
  const auto& lev = H.need(schema::kLevel, 1, n).v;
  const auto& pid = H.need(schema::kPatchId, 1, n).v;
  const auto& sf = H.need(schema::kSourceFace, 1, n).v;
  const auto& nrm = H.need(schema::kNormals, 3, n).v;
  const auto& area = H.need(schema::kArea, 1, n).v;
  const auto& rho = H.need(schema::kReflectance, 3, n).v;
  const auto& le = H.need(schema::kEmission, 3, n).v;
  const auto& L = H.need(schema::kRadiance, 3, n).v;
  const auto& Lin = H.need(schema::kIrradiance, 3, n).v;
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
  // The links one array at a time: a solution of 17 M links holds each as 8-byte values while
  // it is copied into the links, and only one at a time.
  ArrayFile K(lp);
  const size_t m = K.get(schema::kFormFactor, 1).v.size();
  std::vector<Link> links(m);
  auto fill = [&](const char* name, auto set) {
    const auto& v = K.need(name, 1, m).v;
    for (size_t i = 0; i < m; ++i) set(links[i], v, i);
    K.drop(name);
  };
  fill(schema::kReceiver, [&](Link& l, const std::vector<double>& v, size_t i) { l.receiver = intValue(lp, schema::kReceiver, v, i); });
  fill(schema::kSource, [&](Link& l, const std::vector<double>& v, size_t i) { l.source = intValue(lp, schema::kSource, v, i); });
  // Out of float's range (the store's type) is not finite: restore() refuses it by name.
  fill(schema::kFormFactor, [](Link& l, const std::vector<double>& v, size_t i) {
    l.F = std::abs(v[i]) <= std::numeric_limits<float>::max() ? float(v[i]) : std::numeric_limits<float>::infinity();
  });
  fill(schema::kFormFactorSpread, [](Link& l, const std::vector<double>& v, size_t i) { l.Fspread = float(v[i]); });
  fill(schema::kVisibility, [](Link& l, const std::vector<double>& v, size_t i) { l.vis = float(v[i]); });
  fill(schema::kVisClass, [&](Link& l, const std::vector<double>& v, size_t i) {
    if (!(v[i] >= 0 && v[i] <= 2)) throw Error(lp + ": link " + std::to_string(i) + " has a bad VisClass");
    l.cls = VisClass(int(v[i]));
  });
  fill(schema::kRays, [&](Link& l, const std::vector<double>& v, size_t i) { l.rays = uint8_t(integer(lp, schema::kRays, v, i, 0, 255)); });
  LoadedSolution out;
  if (H.has(schema::kCameraEye) && H.has(schema::kCameraTarget) && H.has(schema::kCameraUp) && H.has(schema::kCameraFovY)) {
    const auto& e = H.need(schema::kCameraEye, 3, 1).v;
    const auto& t = H.need(schema::kCameraTarget, 3, 1).v;
    const auto& u = H.need(schema::kCameraUp, 3, 1).v;
    Camera c;
    c.eye = Vec3(e[0], e[1], e[2]);
    c.target = Vec3(t[0], t[1], t[2]);
    c.up = Vec3(u[0], u[1], u[2]);
    c.fovyDeg = H.need(schema::kCameraFovY, 1, 1).v[0];
    out.camera = c;
  }
  out.mesh = std::make_unique<PatchMesh>(meshOfElements(el, sourceFace));
  std::vector<double> exposure;
  if (H.has(schema::kExposure)) {
    const auto& ex = H.need(schema::kExposure, 1, n).v;
    for (size_t i = 0; i < n; ++i)
      if (el[i].parent < 0) exposure.push_back(ex[i]);
  }
  out.solution = std::make_unique<RadiositySolution>(
      RadiositySolution::restore(*out.mesh, std::move(el), std::move(links), std::move(exposure)));
  return out;
}

} // namespace rg
