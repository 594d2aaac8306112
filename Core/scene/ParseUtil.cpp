// The parsing helpers shared by the scene readers (scene/SceneIO.cpp: OBJ/MTL, scene/MgfReader.cpp:
// MGF): messages, strict numbers, files and lines, the material and camera rules.
#include "scene/ParseUtil.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <system_error>

namespace rg {
namespace detail {

namespace fs = std::filesystem;

std::string at(const std::string& file, int line) {
  return file + ":" + std::to_string(line) + ": ";
}

void fail(const std::string& file, int line, const std::string& msg, ErrorKind kind) {
  throw Error(at(file, line) + msg, kind);
}

// A token for a message, quoted: bytes outside printable ASCII are written as \xHH (a binary
// file must not print its bytes back to the terminal), and long tokens are cut at `max` bytes
// (file paths are not cut: squotePath).
std::string squote(std::string_view s, size_t max) {
  static const char* hex = "0123456789abcdef";
  std::string out = "'";
  const size_t n = std::min<size_t>(s.size(), max);
  for (size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  if (s.size() > n) out += "...";
  return out + "'";
}
std::string squotePath(std::string_view s) { return squote(s, std::string_view::npos); }

std::string fmt(double x) {
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
}

std::string fmt(const RGB& c) { return "(" + fmt(c.r) + ", " + fmt(c.g) + ", " + fmt(c.b) + ")"; }

std::string fmt(const Vec3& v) { return "(" + fmt(v.x) + ", " + fmt(v.y) + ", " + fmt(v.z) + ")"; }

bool isFinite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::FILE* openForReading(const std::string& path, const std::string& context, const std::string& what) {
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw Error(context + "cannot open " + what + squotePath(path) + ": is a directory", ErrorKind::IO);
  // A device or a pipe (an include of /dev/zero, say) would be read forever or block.
  const auto st = fs::status(path, ec);
  if (!ec && fs::exists(st) && !fs::is_regular_file(st))
    throw Error(context + "cannot open " + what + squotePath(path) + ": not a regular file", ErrorKind::IO);
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    const int e = errno;
    throw Error(context + "cannot open " + what + squotePath(path) + ": " +
                (e ? std::strerror(e) : "unknown error"), ErrorKind::IO);
  }
  return f;
}

/// Read a whole file. `context` prefixes the message (e.g. "scene.obj:3: ").
std::string readFile(const std::string& path, const std::string& context, const std::string& what) {
  std::FILE* f = openForReading(path, context, what);
  std::string text;
  char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  const bool bad = std::ferror(f) != 0;
  const int e = errno;
  std::fclose(f);
  if (bad)
    throw Error(context + "cannot read " + what + squotePath(path) + ": " +
                (e ? std::strerror(e) : "read error"), ErrorKind::IO);
  return text;
}



/// Whitespace-separated tokens of `line`, up to a comment: a '#' at the start of a token.
void tokenize(std::string_view line, std::vector<std::string_view>& toks) {
  toks.clear();
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && isSpace(line[i])) ++i;
    if (i >= line.size() || line[i] == '#') break;
    size_t j = i;
    while (j < line.size() && !isSpace(line[j])) ++j;
    toks.push_back(line.substr(i, j - i));
    i = j;
  }
}

/// Strict number: the whole token must be a decimal floating-point number ("nan", "inf"
/// are numbers too; the callers reject non-finite values). Returns nullptr or a reason.
const char* parseNumber(std::string_view t, double& out) {
  const char* b = t.data();
  const char* e = b + t.size();
  if (b != e && *b == '+') {  // from_chars does not take a leading '+'
    ++b;
    if (b != e && (*b == '+' || *b == '-')) return "is not a number";
  }
  if (b == e) return "is not a number";
  auto r = std::from_chars(b, e, out);
  if (r.ptr != e || (r.ec != std::errc() && r.ec != std::errc::result_out_of_range))
    return "is not a number";
  if (r.ec == std::errc::result_out_of_range) {
    // Outside the double range: 1e999 must become +inf (then rejected as non-finite),
    // 1e-400 must become 0, as strtod does. from_chars leaves `out` unset, so go through
    // long double, whose exponent range is much wider.
    long double ld = 0;
    auto r2 = std::from_chars(b, e, ld);
    if (r2.ec != std::errc() || r2.ptr != e) return "is out of range";
    out = static_cast<double>(ld);
  }
  return nullptr;
}

/// Strict integer (optional sign). Returns false if the token is not an int.
bool parseInt(std::string_view t, long& out) {
  const char* b = t.data();
  const char* e = b + t.size();
  if (b != e && *b == '+') {
    ++b;
    if (b != e && *b == '-') return false;
  }
  if (b == e) return false;
  auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e;
}

double number(const std::string& file, int line, std::string_view tok, const char* what) {
  double x = 0;
  if (const char* why = parseNumber(tok, x))
    fail(file, line, std::string(what) + " " + squote(tok) + " " + why);
  if (!std::isfinite(x)) fail(file, line, "non-finite " + std::string(what) + " " + squote(tok));
  return x;
}

const char* channelName(int i) { return i == 0 ? "r" : (i == 1 ? "g" : "b"); }

/// The material rules shared by loadObj and validateScene. Returns "" or what is wrong.
std::string checkMaterialValues(const RGB& kd, const RGB& ke) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(kd[i]))
      return std::string("reflectance (Kd) channel ") + channelName(i) + " is not finite: " + fmt(kd);
    if (!(kd[i] >= 0.0 && kd[i] < 1.0))
      return std::string("reflectance (Kd) channel ") + channelName(i) + " = " + fmt(kd[i]) +
             " is outside [0,1): " + fmt(kd);
  }
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(ke[i]))
      return std::string("emission (Ke) channel ") + channelName(i) + " is not finite: " + fmt(ke);
    if (ke[i] < 0.0)
      return std::string("emission (Ke) channel ") + channelName(i) + " = " + fmt(ke[i]) +
             " is negative: " + fmt(ke);
  }
  return {};
}

const char* const kCameraFormat =
    "expected '# radgather-camera eye X Y Z target X Y Z up X Y Z fovy DEG'";

/// Geometric camera rules shared by loadObj and validateScene. Returns "" or what is wrong.
std::string checkCamera(const Camera& c) {
  if (!isFinite(c.eye) || !isFinite(c.target) || !isFinite(c.up) || !std::isfinite(c.fovyDeg))
    return "non-finite camera value";
  if (!(c.fovyDeg > 0.0 && c.fovyDeg < 180.0))
    return "fovy " + fmt(c.fovyDeg) + " must be in (0,180) degrees";
  const Vec3 dir = c.target - c.eye;
  const double ld = glm::length(dir), lu = glm::length(c.up);
  if (!(ld > 0.0)) return "eye and target are the same point " + fmt(c.eye);
  if (!(lu > 0.0)) return "up vector is zero";
  if (!(glm::length(glm::cross(dir, c.up)) > 1e-12 * ld * lu))
    return "up vector " + fmt(c.up) + " is parallel to the view direction " + fmt(dir);
  return {};
}

Camera parseCamera(const std::string& file, int line, const std::vector<std::string_view>& t) {
  auto bad = [&](const std::string& why) {
    fail(file, line, "malformed radgather-camera line: " + why + "; " + kCameraFormat);
  };
  Camera cam;
  bool seen[4] = {false, false, false, false};
  size_t i = 1;
  while (i < t.size()) {
    const std::string_view key = t[i];
    int k = -1;
    if (key == "eye") k = 0;
    else if (key == "target") k = 1;
    else if (key == "up") k = 2;
    else if (key == "fovy") k = 3;
    else bad("unexpected token " + squote(key));
    if (seen[k]) bad(squote(key) + " given twice");
    seen[k] = true;
    const size_t n = k == 3 ? 1 : 3;
    double v[3] = {0, 0, 0};
    for (size_t j = 0; j < n; ++j) {
      if (i + 1 + j >= t.size() || parseNumber(t[i + 1 + j], v[j]) != nullptr) {
        bad(std::string(key) + " needs " + (n == 1 ? "1 number" : "3 numbers") +
            (i + 1 + j < t.size() ? ", got " + squote(t[i + 1 + j]) : std::string(", line ends early")));
      }
      if (!std::isfinite(v[j])) bad("non-finite " + std::string(key) + " value " + squote(t[i + 1 + j]));
    }
    if (k == 0) cam.eye = Vec3(v[0], v[1], v[2]);
    else if (k == 1) cam.target = Vec3(v[0], v[1], v[2]);
    else if (k == 2) cam.up = Vec3(v[0], v[1], v[2]);
    else cam.fovyDeg = v[0];
    i += 1 + n;
  }
  static const char* const names[4] = {"eye", "target", "up", "fovy"};
  for (int k = 0; k < 4; ++k)
    if (!seen[k]) bad(std::string("missing '") + names[k] + "'");
  const std::string why = checkCamera(cam);
  if (!why.empty()) fail(file, line, "radgather-camera: " + why);
  return cam;
}

}  // namespace detail
}  // namespace rg
