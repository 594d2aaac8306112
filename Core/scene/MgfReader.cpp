// MGF 2.0 (Greg Ward's Materials and Geometry Format) scene loading for RadGather: one strict
// pass over the file and the files it includes (an array's context is read once per instance),
// building the Scene directly. What is supported
// and how colours, units and curved primitives are converted is documented at loadMgf in
// scene/Scene.h; the parsing helpers (numbers, messages, files) are the OBJ reader's
// (scene/ParseUtil.h).
//
// Semantics follow the MGF specification and its reference parser (mgflib): contexts (colour,
// material, vertex) are global and named, vertices are transformed by the xf context in effect
// where they are used (not where they are defined), and the material and colour in effect when
// an rd or ed is given are the ones it applies to.

#include "scene/Scene.h"
#include "scene/ParseUtil.h"
#include "scene/Colorimetry.h"
#include "scene/MgfPrimitives.h"
#include "Error.h"

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string_view>
#include <system_error>
#include <tuple>
#include <unordered_map>

namespace rg {
namespace {

namespace fs = std::filesystem;
using namespace detail;
using namespace cie;

/// Lumens per watt used to turn MGF's photometric emittance (lm/m^2) into watts: the white
/// luminous efficacy of Radiance (WHTEFFICACY), which its MGF translator mgf2rad uses.
constexpr double kWhiteEfficacy = 179.0;
constexpr int kMaxIncludeDepth = 64;
/// Largest repeat count (xf -i) and number of instances of an array (xf -a).
constexpr long kMaxRepeat = 1000000;

/// Largest reflectance channel: RadGather needs reflectances below 1.
constexpr double kMaxReflectance = 0.999;

// ---------------------------------------------------------------------------------------
// Transforms: similarity transforms, world = a * p + t

struct Xform {
  glm::dmat3 a{1.0};
  Vec3 t{0.0};
  bool mirrored = false;  ///< determinant < 0: polygons are reversed to keep their front side
  Vec3 point(const Vec3& p) const { return a * p + t; }
};

/// `outer` applied after `inner`.
Xform compose(const Xform& outer, const Xform& inner) {
  Xform x;
  x.a = outer.a * inner.a;
  x.t = outer.a * inner.t + outer.t;
  x.mirrored = outer.mirrored != inner.mirrored;
  return x;
}

/// x applied n times (n >= 0), in O(log n) compositions.
Xform power(Xform x, long n) {
  Xform r;
  for (; n > 0; n >>= 1) {
    if (n & 1) r = compose(x, r);
    x = compose(x, x);
  }
  return r;
}

Xform rotation(int axis, double degrees) {
  const double r = degrees * (kPi / 180.0), c = std::cos(r), s = std::sin(r);
  Xform x;
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;  // counter-clockwise seen from +axis
  x.a[i][i] = c;  // glm: a[column][row]
  x.a[i][j] = s;
  x.a[j][i] = -s;
  x.a[j][j] = c;
  return x;
}

/// The arguments of an xf (or i) entity, as Radiance's xform reads them: segments applied in
/// order, the first one once, each one after an "-i N" N times, each one after an "-a N" k times
/// in instance k (0 to N-1) of an array.
struct XformSpec {
  struct Part {
    Xform x;
    long n = 1;          ///< -i: times applied; -a: number of instances
    bool array = false;  ///< an -a segment
  };
  std::vector<Part> parts{Part{}};
  std::vector<long> counts;  ///< the instance counts of the -a segments, in order

  Xform at(const std::vector<long>& index) const {
    Xform x;
    size_t k = 0;
    for (const Part& p : parts) x = compose(power(p.x, p.array ? index[k++] : p.n), x);
    return x;
  }
  /// The next array instance (the first index varies fastest); false after the last one.
  bool next(std::vector<long>& index) const {
    for (size_t k = 0; k < counts.size(); ++k) {
      if (++index[k] < counts[k]) return true;
      index[k] = 0;
    }
    return false;
  }
};

/// One level of the transform stack: an xf context (or an include's transform).
struct XfLevel {
  Xform current;     ///< world transform in effect
  Xform parent;      ///< that of the level below
  XformSpec spec;
  std::vector<long> index;  ///< instance of an array being read
  size_t start = 0;         ///< the xf entity, to read the context again for the next instance
};

// ---------------------------------------------------------------------------------------
// The reader

struct Colour {
  Xyz xyz = kWhiteE;
  std::string invalid;  ///< why it cannot be used ("" if it can): a cxy with y = 0, ...
};

struct Material {
  RGB rho{0.0};  ///< reflectance of the last rd, in its colour
  RGB le{0.0};   ///< emitted radiance of the last ed, in its colour
};

struct Vertex {
  Vec3 p{0.0}, n{0.0};
};

/// A named context (colour, material, vertex): slot 0 is the unnamed one.
template <class T>
struct Contexts {
  explicit Contexts(const T& d = T{}) : def(d), items{d} {}
  T def;  ///< what "k name =" starts from and "k" alone resets the unnamed context to
  std::vector<T> items;
  std::vector<std::string> names{""};
  std::unordered_map<std::string, size_t> byName;
  size_t current = 0;
};

/// An error in an included file: the message and the include lines that lead to it, innermost
/// first; turned into one rg::Error by loadMgf.
struct IncludedError {
  std::string what;
  ErrorKind kind;
  std::vector<std::string> chain;
};

class MgfReader {
public:
  MgfReader(Scene& scene, int segments, const MgfLimits& limits) : scene_(scene), segments_(segments), limits_(limits) {}

  void readTop(const std::string& path) {
    const std::string text = readFile(path, "", "");
    include_.push_back(canonical(path));
    top_ = true;
    processFile(path, text);
  }

private:
  Scene& scene_;
  const int segments_;
  /// Bounds on the output (a file including another many times over, legal and exponential when
  /// nested, fails with a message instead of exhausting memory) and on the entities read (time).
  const MgfLimits limits_;
  Contexts<Colour> colours_;
  Contexts<Material> materials_;
  Contexts<Vertex> vertices_;
  std::vector<XfLevel> xf_{XfLevel{}};
  std::vector<std::string> include_;        ///< canonical paths of the files being read
  std::map<std::string, std::string> texts_;  ///< included files read so far
  std::map<std::tuple<std::string, double, double, double, double, double, double>, int> sceneMaterial_;
  std::map<std::string, int> materialNames_;  ///< times each name is used in Scene::materials
  bool top_ = true;
  size_t entitiesRead_ = 0;
  int topLine_ = 0;  ///< line in the top-level file (of the entity, or of the include leading to it)

  // The per-entity state.
  std::string file_;
  int line_ = 0;
  const std::vector<std::string_view>* toks_ = nullptr;

  [[noreturn]] void error(const std::string& msg) const { fail(file_, line_, msg); }
  std::string where() const { return file_ + ":" + std::to_string(line_); }

  static std::string canonical(const std::string& path) {
    std::error_code ec;
    const fs::path c = fs::weakly_canonical(fs::path(path), ec);
    return ec ? fs::path(path).lexically_normal().string() : c.string();
  }

  const std::vector<std::string_view>& t() const { return *toks_; }
  size_t nargs() const { return t().size() - 1; }
  std::string kw() const { return std::string(t()[0]); }

  void expectArgs(size_t n, const char* usage) const {
    if (nargs() != n)
      error(kw() + " needs " + std::to_string(n) + (n == 1 ? " argument" : " arguments") + " (" + usage +
            "), got " + std::to_string(nargs()));
  }

  double num(size_t i, const char* what) const { return number(file_, line_, t()[i], what); }

  double numIn(size_t i, const char* what, double lo, double hi) const {
    const double x = num(i, what);
    if (!(x >= lo && x <= hi))
      error(std::string(what) + " " + squote(t()[i]) + " is outside [" + fmt(lo) + ", " + fmt(hi) + "]");
    return x;
  }

  double radius(size_t i, const char* what) const {
    const double r = num(i, what);
    if (!(std::fabs(r) <= kMaxCoordinate)) error(std::string(what) + " " + squote(t()[i]) + " is too large");
    return r;
  }

  const Vertex& vertex(size_t i) const {
    auto it = vertices_.byName.find(std::string(t()[i]));
    if (it == vertices_.byName.end()) error("unknown vertex " + squote(t()[i]));
    return vertices_.items[it->second];
  }

  // ---- Files and lines

  struct Entity {
    int line;
    std::string text;
  };

  /// The entities of a file: its non-blank lines, a line ending with a backslash joined with
  /// the next (the entity has the number of its first line).
  static std::vector<Entity> entities(std::string_view text) {
    std::vector<Entity> out;
    std::string joined;
    int startLine = 0;
    forEachLine(text, [&](int line, std::string_view raw) {
      const bool continues = !raw.empty() && raw.back() == '\\';
      if (continues) raw.remove_suffix(1);
      if (joined.empty()) startLine = line;
      joined.append(raw);
      if (continues) {
        joined.push_back(' ');
        return;
      }
      if (joined.find_first_not_of(" \t\r\v\f") != std::string::npos) out.push_back({startLine, std::move(joined)});
      joined.clear();
    });
    if (joined.find_first_not_of(" \t\r\v\f") != std::string::npos) out.push_back({startLine, std::move(joined)});
    return out;
  }

  void processFile(const std::string& file, std::string_view text) {
    const std::vector<Entity> ents = entities(text);
    const size_t xfBase = xf_.size();
    size_t objects = 0;
    std::vector<std::string_view> toks;
    for (size_t e = 0; e < ents.size(); ++e) {
      const std::string_view raw = ents[e].text;
      file_ = file;
      line_ = ents[e].line;
      if (++entitiesRead_ > limits_.maxEntities)
        error("more than " + std::to_string(limits_.maxEntities) +
              " entities read (arrays or includes repeat too much)");
      if (top_) topLine_ = line_;
      const size_t s = raw.find_first_not_of(" \t\r\v\f");
      if (raw[s] == '#') {  // comment, possibly the RadGather camera
        tokenize(raw.substr(s + 1), toks);
        if (!toks.empty() && toks[0] == "radgather-camera") {
          if (scene_.camera) error("second radgather-camera line (the camera is already set)");
          scene_.camera = parseCamera(file, line_, toks);
        }
        continue;
      }
      tokenize(raw, toks);
      if (toks.empty()) continue;
      toks_ = &toks;
      const std::string_view k = toks[0];
      if (k == "o") {
        if (nargs() > 1) error("o needs an object name or nothing (to end the object), got " +
                               std::to_string(nargs()) + " arguments");
        if (nargs() == 1) {
          ++objects;
        } else {
          if (objects == 0) error("o without a name ends an object, but no object is open in this file");
          --objects;
        }
      } else if (k == "xf") {
        if (nargs() == 0) {
          if (xf_.size() == xfBase) error("xf without arguments ends a transform, but none is open in this file");
          XfLevel& x = xf_.back();
          if (x.spec.next(x.index)) {  // the next instance of an array: read the context again
            x.current = compose(x.parent, x.spec.at(x.index));
            e = x.start;
            continue;
          }
          xf_.pop_back();
        } else {
          XfLevel x;
          x.spec = parseXform(1);
          x.index.assign(x.spec.counts.size(), 0);
          x.parent = xf_.back().current;
          x.current = compose(x.parent, x.spec.at(x.index));
          x.start = e;
          xf_.push_back(std::move(x));
        }
      } else if (k == "i") {
        include();
      } else {
        handle(k);
      }
    }
    if (xf_.size() != xfBase) {
      file_ = file;
      throw Error(file + ": " + std::to_string(xf_.size() - xfBase) +
                  " xf transform(s) not ended at the end of the file (an 'xf' line without arguments ends one)");
    }
  }

  void include() {
    if (nargs() < 1) error("i needs a file name (and optionally a transform)");
    fs::path p{std::string(t()[1])};
    if (p.is_relative()) p = fs::path(file_).parent_path() / p;
    const std::string resolved = p.lexically_normal().string();
    const std::string canon = canonical(resolved);
    const std::string here = file_;
    const int line = line_;
    for (const auto& f : include_)
      if (f == canon) error("include cycle: " + squotePath(resolved) + " is already being read");
    if (include_.size() >= size_t(kMaxIncludeDepth))
      error("includes nested more than " + std::to_string(kMaxIncludeDepth) + " levels deep");
    const XformSpec spec = nargs() > 1 ? parseXform(2) : XformSpec{};
    auto it = texts_.find(canon);
    if (it == texts_.end())
      it = texts_.emplace(canon, readFile(resolved, at(here, line), "include file ")).first;
    const std::string& text = it->second;

    include_.push_back(canon);
    const bool wasTop = top_;
    top_ = false;
    std::vector<long> index(spec.counts.size(), 0);
    do {  // once, or once per instance of an array (-a)
      XfLevel x;
      x.parent = xf_.back().current;
      x.current = compose(x.parent, spec.at(index));
      xf_.push_back(std::move(x));
      try {
        processFile(resolved, text);
      } catch (IncludedError& e) {
        e.chain.push_back(here + ":" + std::to_string(line));
        throw;
      } catch (const Error& e) {
        throw IncludedError{e.what(), e.kind(), {here + ":" + std::to_string(line)}};
      }
      xf_.pop_back();
    } while (spec.next(index));
    top_ = wasTop;
    include_.pop_back();
  }

  /// The transform arguments t()[first..]: each acts on the object as already transformed by
  /// the ones before it; "-a N" starts the arguments repeated 0 to N-1 times for the N
  /// instances of an array, "-i N" those repeated N times.
  XformSpec parseXform(size_t first) const {
    XformSpec spec;  // parts = {identity, applied once}
    size_t i = first;
    auto apply = [&](const Xform& x) { spec.parts.back().x = compose(x, spec.parts.back().x); };
    auto args = [&](size_t n) {
      if (i + n >= t().size())
        error("transform " + squote(t()[i]) + " needs " + std::to_string(n) + (n == 1 ? " number" : " numbers"));
    };
    auto count = [&](const char* what, long lo) {
      long n = 0;
      if (!parseInt(t()[i + 1], n) || n < lo || n > kMaxRepeat)
        error(std::string(what) + " (an integer in [" + std::to_string(lo) + ", " + std::to_string(kMaxRepeat) +
              "]), got " + squote(t()[i + 1]));
      return n;
    };
    while (i < t().size()) {
      const std::string_view a = t()[i];
      if (a == "-t") {
        args(3);
        Xform x;
        x.t = Vec3(num(i + 1, "translation"), num(i + 2, "translation"), num(i + 3, "translation"));
        if (!(maxAbs(x.t) <= kMaxCoordinate))
          error("translation is too large: |x| must be at most 1e60");
        apply(x);
        i += 4;
      } else if (a == "-rx" || a == "-ry" || a == "-rz") {
        args(1);
        apply(rotation(a[2] - 'x', num(i + 1, "rotation angle")));
        i += 2;
      } else if (a == "-s") {
        args(1);
        const double s = num(i + 1, "scale factor");
        if (!(s > 0.0 && s <= 1e30))
          error("scale factor " + squote(t()[i + 1]) + " must be positive and at most 1e30 (mirror with -mx, -my, -mz)");
        Xform x;
        x.a = glm::dmat3(s);
        apply(x);
        i += 2;
      } else if (a == "-mx" || a == "-my" || a == "-mz") {
        Xform x;
        x.a[a[2] - 'x'][a[2] - 'x'] = -1.0;
        x.mirrored = true;
        apply(x);
        i += 1;
      } else if (a == "-i" || a == "-a") {
        args(1);
        const bool array = a == "-a";
        const long n = array ? count("-a needs a number of instances", 1) : count("-i needs a repeat count", 0);
        spec.parts.push_back({Xform{}, n, array});
        if (array) spec.counts.push_back(n);
        i += 2;
      } else {
        error("unknown transform argument " + squote(a) +
              " (expected -t, -rx, -ry, -rz, -s, -mx, -my, -mz, -i or -a)");
      }
    }
    double instances = 1;
    for (long n : spec.counts) instances *= double(n);
    if (instances > double(kMaxRepeat)) error("the transform makes more than " + std::to_string(kMaxRepeat) + " instances");
    return spec;
  }

  // ---- Contexts

  /// c, m and v: "k" (the unnamed context, reset), "k name" (select), "k name =" (define
  /// from the default), "k name = template" (define as a copy).
  template <class T>
  void context(Contexts<T>& c, const char* what) {
    const size_t n = nargs();
    if (n == 0) {
      c.items[0] = c.def;
      c.current = 0;
      return;
    }
    const std::string name(t()[1]);
    auto it = c.byName.find(name);
    if (n == 1) {
      if (it == c.byName.end()) error("unknown " + std::string(what) + " " + squote(name));
      c.current = it->second;
      return;
    }
    if (n > 3 || t()[2] != "=")
      error("expected '" + kw() + "', '" + kw() + " name', '" + kw() + " name =' or '" + kw() +
            " name = template', got " + std::to_string(n) + " arguments");
    T value = c.def;
    if (n == 3) {
      auto tpl = c.byName.find(std::string(t()[3]));
      if (tpl == c.byName.end()) error("unknown " + std::string(what) + " " + squote(t()[3]) + " as template");
      value = c.items[tpl->second];
    }
    if (it == c.byName.end()) {
      it = c.byName.emplace(name, c.items.size()).first;
      c.items.push_back(value);
      c.names.push_back(name);
    } else {
      c.items[it->second] = value;
    }
    c.current = it->second;
  }

  Colour& colour() { return colours_.items[colours_.current]; }
  /// The colour in effect, for an rd or ed. One without a luminance (cxy with y = 0, a black
  /// spectrum) makes that rd or ed black, with a warning, as RenderPark does (its hospital has
  /// "cxy 0.4 0" for a purple lamp).
  Xyz usableColour() {
    if (!colour().invalid.empty()) {
      warn("material " + materialName() + ": the colour in effect has no luminance, so its " + kw() +
           " is black: " + colour().invalid);
      return Xyz(0.0);
    }
    return colour().xyz;
  }
  // An included file read many times repeats its warnings: each distinct one is kept once.
  void warn(const std::string& msg) {
    ++scene_.warningCount;
    if (scene_.warnings.size() >= kMaxSceneWarnings) return;  // counted only: arrays repeat them
    const std::string w = where() + ": " + msg;
    if (warned_.insert(w).second) scene_.warnings.push_back(w);
  }
  std::set<std::string> warned_;
  Material& material() { return materials_.items[materials_.current]; }
  std::string materialName() const {
    return materials_.current ? squote(materials_.names[materials_.current]) : std::string("(unnamed)");
  }

  void handle(std::string_view k) {
    if (k == "c") {
      context(colours_, "colour");
    } else if (k == "cxy") {
      expectArgs(2, "x y");
      const double x = num(1, "chromaticity"), y = num(2, "chromaticity");
      if (!(x >= 0.0 && y >= 0.0 && x + y <= 1.0))
        error("chromaticity (" + fmt(x) + ", " + fmt(y) + ") is not valid: x >= 0, y >= 0 and x + y <= 1");
      // y = 0 (no luminance) is legal MGF as long as nothing uses it.
      colour() = y > 0.0 ? Colour{fromChromaticity(x, y), ""}
                         : Colour{kWhiteE, "its chromaticity (" + fmt(x) + ", 0), " + where() + ", has y = 0"};
    } else if (k == "cspec") {
      cspec();
    } else if (k == "cct") {
      expectArgs(1, "temperature in kelvin");
      const double T = num(1, "temperature");
      if (!(T >= 100.0 && T <= 1e6)) error("colour temperature " + squote(t()[1]) + " is outside [100, 1e6] K");
      constexpr double c2 = 1.4387769e-2;  // second radiation constant [m K]
      Xyz c;
      if (!xyzOfSpectrum([&](double nm) {  // Planck's law, relative
            const double l = nm * 1e-9;
            return 1.0 / (std::pow(l / 1e-6, 5.0) * std::expm1(c2 / (l * T)));
          }, c))
        error("colour temperature " + squote(t()[1]) + " gives no luminance");
      colour() = Colour{c, ""};
    } else if (k == "cmix") {
      if (nargs() < 2 || nargs() % 2)
        error("cmix needs pairs of a weight and a colour name (w1 c1 w2 c2 ...), got " + std::to_string(nargs()) +
              " arguments");
      Xyz sum(0.0);
      double wsum = 0;
      for (size_t i = 1; i < t().size(); i += 2) {
        const double w = num(i, "weight");
        if (!(w >= 0.0)) error("cmix weight " + squote(t()[i]) + " is negative");
        auto it = colours_.byName.find(std::string(t()[i + 1]));
        if (it == colours_.byName.end()) error("unknown colour " + squote(t()[i + 1]));
        const Colour& c = colours_.items[it->second];
        if (!c.invalid.empty() && w > 0.0) {
          colour() = Colour{kWhiteE, "it mixes " + squote(t()[i + 1]) + ": " + c.invalid};
          return;
        }
        sum += w * c.xyz;
        wsum += w;
      }
      if (!(wsum > 0.0)) error("cmix weights are all zero");
      colour() = Colour{sum / sum.y, ""};
    } else if (k == "m") {
      context(materials_, "material");
    } else if (k == "sides") {
      expectArgs(1, "1 or 2");
      if (t()[1] != "1" && t()[1] != "2") error("sides must be 1 or 2, got " + squote(t()[1]));
    } else if (k == "rd") {
      expectArgs(1, "diffuse reflectance");
      const double rd = numIn(1, "diffuse reflectance", 0.0, 1.0);
      const Xyz c = usableColour();
      material().rho = c == Xyz(0.0) ? RGB(0.0) : toRgb(c, rd, kMaxReflectance);
    } else if (k == "ed") {
      expectArgs(1, "diffuse emittance in lm/m^2");
      const double ed = numIn(1, "diffuse emittance", 0.0, 1e30);
      const Xyz c = usableColour();
      material().le = c == Xyz(0.0) ? RGB(0.0) : toRgb(c, ed / (kPi * kWhiteEfficacy), HUGE_VAL);
    } else if (k == "td") {
      expectArgs(1, "diffuse transmittance");
      numIn(1, "diffuse transmittance", 0.0, 1.0);
    } else if (k == "rs" || k == "ts") {
      expectArgs(2, k == "rs" ? "specular reflectance and roughness" : "specular transmittance and roughness");
      numIn(1, k == "rs" ? "specular reflectance" : "specular transmittance", 0.0, 1.0);
      numIn(2, "roughness", 0.0, 1e30);
    } else if (k == "ir") {
      expectArgs(2, "real and imaginary index of refraction");
      numIn(1, "index of refraction", 1e-30, 1e30);
      num(2, "index of refraction");
    } else if (k == "v") {
      context(vertices_, "vertex");
    } else if (k == "p" || k == "n") {
      expectArgs(3, k == "p" ? "x y z" : "nx ny nz");
      Vec3 v;
      for (int i = 0; i < 3; ++i) {
        v[i] = num(1 + i, k == "p" ? "coordinate" : "normal component");
        if (!(std::fabs(v[i]) <= kMaxCoordinate))
          error((k == "p" ? "coordinate " : "normal component ") + squote(t()[1 + i]) +
                " is too large: |x| must be at most 1e60");
      }
      Vertex& vx = vertices_.items[vertices_.current];
      (k == "p" ? vx.p : vx.n) = v;
    } else if (k == "f") {
      if (nargs() < 3) error("face needs at least 3 vertices, got " + std::to_string(nargs()));
      LocalMesh m;
      m.faces.emplace_back();
      for (size_t i = 1; i < t().size(); ++i) {
        m.faces[0].push_back(static_cast<int>(m.points.size()));
        m.points.push_back(vertex(i).p);
      }
      emit(m);
    } else if (k == "sph") {
      expectArgs(2, "centre vertex and radius");
      sphere(vertex(1).p, radius(2, "radius"));
    } else if (k == "cyl") {
      expectArgs(3, "vertex, radius, vertex");
      const double r = radius(2, "radius");
      if (r == 0.0) error("cylinder radius is zero");
      frustum(1, r, 3, r);
    } else if (k == "cone") {
      expectArgs(4, "vertex, radius, vertex, radius");
      frustum(1, radius(2, "radius"), 3, radius(4, "radius"));
    } else if (k == "prism") {
      prism();
    } else if (k == "ring") {
      expectArgs(3, "centre vertex, inner and outer radius");
      ring();
    } else if (k == "torus") {
      expectArgs(3, "centre vertex, inner and outer radius");
      torus();
    } else if (k == "ies") {
      error("ies (IES luminaire data) is not supported by RadGather's MGF reader");
    } else if (k == "fh") {
      error("fh (faces with holes) is not supported by RadGather's MGF reader");
    } else {
      // Skipped, as mgflib's and RenderPark's parsers do; the front end shows the warning.
      warn("unknown entity " + squote(k) + " skipped (not an MGF 2.0 entity)");
    }
  }

  void cspec() {
    if (nargs() < 4)
      error("cspec needs the wavelength range and at least 2 values (l_min l_max v1 v2 ...), got " +
            std::to_string(nargs()) + " arguments");
    const double lo = num(1, "wavelength"), hi = num(2, "wavelength");
    if (!(lo > 0.0 && hi > lo)) error("cspec wavelength range [" + fmt(lo) + ", " + fmt(hi) + "] nm is empty or not positive");
    std::vector<double> v;  // negative values are legal (the CIE daylight components have some)
    for (size_t i = 3; i < t().size(); ++i) v.push_back(num(i, "spectral value"));
    const double step = (hi - lo) / double(v.size() - 1);
    Xyz c;
    const bool ok = xyzOfSpectrum([&](double nm) {  // linear between the samples, 0 outside
      if (nm < lo || nm > hi) return 0.0;
      const double u = (nm - lo) / step;
      const size_t i = std::min(static_cast<size_t>(u), v.size() - 2);
      const double f = u - double(i);
      return v[i] * (1.0 - f) + v[i + 1] * f;
    }, c);
    if (!ok)
      colour() = Colour{kWhiteE, "its spectrum, " + where() +
                                     ", has no luminance where the eye is sensitive (380 to 780 nm)"};
    else if (c.x < 0.0 || c.z < 0.0)
      colour() = Colour{kWhiteE, "its spectrum, " + where() + ", has a negative X or Z tristimulus value"};
    else
      colour() = Colour{c, ""};
  }

  // ---- Geometry

  int sceneMaterial() {
    const RGB rho = material().rho, le = material().le;
    const std::string& name = materials_.names[materials_.current];
    const auto key = std::make_tuple(name, rho.r, rho.g, rho.b, le.r, le.g, le.b);
    auto it = sceneMaterial_.find(key);
    if (it != sceneMaterial_.end()) return it->second;
    const std::string base = name.empty() ? std::string("default") : name;
    const int uses = materialNames_[base]++;
    const int id = static_cast<int>(scene_.materials.size());
    scene_.materials.push_back({uses ? base + "#" + std::to_string(uses + 1) : base, rho, le});
    sceneMaterial_.emplace(key, id);
    return id;
  }

  /// Transforms the mesh with the current xf and appends it to the scene with the current
  /// material. Repeated vertices (the poles of a sphere, a cone's apex) are dropped from faces.
  void emit(const LocalMesh& m) {
    const Xform& x = xf_.back().current;
    const int material = sceneMaterial();
    const int base = static_cast<int>(scene_.vertices.size());
    if (scene_.faces.size() + m.faces.size() > limits_.maxFaces ||
        scene_.vertices.size() + m.points.size() > size_t(INT_MAX))
      error("the scene has more than " + std::to_string(limits_.maxFaces) + " faces or " + std::to_string(INT_MAX) +
            " vertices");
    for (const Vec3& p : m.points) {
      const Vec3 w = x.point(p);
      if (!(maxAbs(w) <= kMaxCoordinate))
        error("transformed coordinate " + fmt(w) + " is too large: |x| must be at most 1e60");
      scene_.vertices.push_back(w);
    }
    for (const auto& f : m.faces) {
      Face face;
      face.material = material;
      face.sourceLine = topLine_;
      for (int i : f)
        if (face.vertices.empty() || face.vertices.back() != base + i) face.vertices.push_back(base + i);
      while (face.vertices.size() > 1 && face.vertices.front() == face.vertices.back()) face.vertices.pop_back();
      if (face.vertices.size() < 3) continue;
      if (x.mirrored) std::reverse(face.vertices.begin(), face.vertices.end());
      scene_.faces.push_back(std::move(face));
    }
  }

  /// Sphere: segments_ around the local z axis, segments_/2 bands from pole to pole.
  void sphere(const Vec3& c, double r) {
    if (r == 0.0) error("sphere radius is zero");
    emit(tessellateSphere(c, r, segments_));
  }

  /// Cone frustum (cone and cyl): open-ended, segments_ faces around the axis.
  void frustum(size_t i1, double r1, size_t i2, double r2) {
    const Vec3 p1 = vertex(i1).p, p2 = vertex(i2).p;
    if (r1 == 0.0 && r2 == 0.0) error("cone radii are both zero");
    if ((r1 < 0.0 && r2 > 0.0) || (r1 > 0.0 && r2 < 0.0))
      error("cone radii have opposite signs (both negative makes the surface face inward)");
    const double len = glm::length(p2 - p1);
    if (!(len > 0.0))
      error("the axis has zero length: vertices " + squote(t()[i1]) + " and " + squote(t()[i2]) + " are at the same point");
    Vec3 u, v;
    axesAround((p2 - p1) / len, u, v);
    emit(tessellateFrustum(p1, r1, p2, r2, u, v, segments_));
  }

  void prism() {
    if (nargs() < 4) error("prism needs at least 3 vertices and a length, got " + std::to_string(nargs()) + " arguments");
    const double len = radius(nargs(), "prism length");
    if (len == 0.0) error("prism length is zero");
    LocalMesh m;
    const int nb = static_cast<int>(nargs()) - 1;
    Vec3 nrm(0.0);  // Newell normal of the base
    for (int i = 0; i < nb; ++i) m.points.push_back(vertex(1 + i).p);
    for (int i = 0; i < nb; ++i) nrm += glm::cross(m.points[i], m.points[(i + 1) % nb]);
    const double l = glm::length(nrm);
    if (!(l > 0.0)) error("prism base has no area (its vertices are collinear)");
    nrm /= l;
    // The solid lies behind the base (whose front is by the right-hand rule) for a positive
    // length, in front of it for a negative one; its faces then face inward.
    for (int i = 0; i < nb; ++i) m.points.push_back(m.points[i] - len * nrm);
    std::vector<int> base, top;
    for (int i = 0; i < nb; ++i) {
      base.push_back(i);
      top.push_back(2 * nb - 1 - i);
      const int prev = (i + nb - 1) % nb;
      m.faces.push_back({nb + i, i, prev, nb + prev});
    }
    m.faces.push_back(base);
    m.faces.push_back(top);
    emit(m);
  }

  /// The centre vertex's normal, normalised, for ring and torus.
  Vec3 axisOf(const Vertex& c) const {
    const double l = glm::length(c.n);
    if (!(l > 0.0)) error(kw() + " centre vertex " + squote(t()[1]) + " has no normal (give it one with 'n')");
    return c.n / l;
  }

  void ring() {
    const Vertex& c = vertex(1);
    const Vec3 w = axisOf(c);
    const double rmin = radius(2, "inner radius"), rmax = radius(3, "outer radius");
    if (!(rmin >= 0.0 && rmax > rmin)) error("ring radii must satisfy 0 <= inner < outer, got " + fmt(rmin) + " and " + fmt(rmax));
    Vec3 u, v;
    axesAround(w, u, v);
    emit(tessellateRing(c.p, u, v, rmin, rmax, segments_));
  }

  /// Torus: segments_ around the axis and segments_ around the tube.
  void torus() {
    const Vertex& c = vertex(1);
    const Vec3 w = axisOf(c);
    const double rmin = radius(2, "inner radius"), rmax = radius(3, "outer radius");
    const bool inward = rmin < 0.0;
    if (rmin == 0.0 || (inward ? !(rmax < rmin) : !(rmax > rmin)))
      error("torus radii must satisfy 0 < inner < outer (both negative to face inward), got " + fmt(rmin) + " and " +
            fmt(rmax));
    Vec3 u, v;
    axesAround(w, u, v);
    emit(tessellateTorus(c.p, w, u, v, rmin, rmax, inward, segments_));
  }
};

}  // namespace

Scene loadMgf(const std::string& path, int circleSegments, const MgfLimits& limits) {
  if (circleSegments < 4 || circleSegments > 4096 || circleSegments % 2)
    throw Error("loadMgf: the number of circle segments must be even and in [4, 4096], got " +
                std::to_string(circleSegments));
  Scene scene;
  scene.source = path;
  MgfReader reader(scene, circleSegments, limits);
  try {
    reader.readTop(path);
  } catch (const IncludedError& e) {
    std::string chain;
    for (const auto& c : e.chain) chain += (chain.empty() ? " (included from " : ", from ") + c;
    throw Error(e.what + chain + ")", e.kind);
  }
  if (scene.faces.empty()) throw Error(path + ": empty scene: no faces");
  validateScene(scene);
  return scene;
}

}  // namespace rg
