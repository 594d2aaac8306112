#pragma once
// Internal to the scene readers (scene/SceneIO.cpp for OBJ/MTL, scene/MgfReader.cpp for MGF): the
// helpers they share, so that both report problems the same way ("file:line: message", tokens
// quoted printably) and parse numbers with the same strict rules. Not part of the public API.
#include "scene/Scene.h"
#include "Error.h"

#include <climits>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace rg {
namespace detail {

/// "file:line: ".
std::string at(const std::string& file, int line);

/// Throws rg::Error("file:line: msg", kind).
[[noreturn]] void fail(const std::string& file, int line, const std::string& msg,
                       ErrorKind kind = ErrorKind::Input);

/// Largest coordinate magnitude accepted: its fourth power (form factor kernels) stays finite.
constexpr double kMaxCoordinate = 1e60;

/// A token for a message, quoted: bytes outside printable ASCII are written as \xHH (a binary
/// file must not print its bytes back to the terminal), and long tokens are cut at `max` bytes.
std::string squote(std::string_view s, size_t max = 40);
/// squote without the cut, for file paths.
std::string squotePath(std::string_view s);

/// Numbers for messages, with 17 significant digits.
std::string fmt(double x);
std::string fmt(const RGB& c);
std::string fmt(const Vec3& v);

bool isFinite(const Vec3& v);

/// Largest absolute component (NaN if one is NaN, so that "!(maxAbs(v) <= limit)" rejects it).
inline double maxAbs(const Vec3& v) {
  if (!isFinite(v)) return std::isnan(v.x + v.y + v.z) ? v.x + v.y + v.z : HUGE_VAL;
  return std::fmax(std::fabs(v.x), std::fmax(std::fabs(v.y), std::fabs(v.z)));
}

/// Read a whole file. `context` prefixes the message (e.g. "scene.obj:3: "), `what` names the
/// file's role ("material library "). Throws rg::Error (IO).
std::string readFile(const std::string& path, const std::string& context, const std::string& what);
/// readFile's checks (a directory, a device or a pipe, a file that will not open: I/O errors)
/// and the open file, for a reader that reads it in pieces. The caller closes it.
std::FILE* openForReading(const std::string& path, const std::string& context, const std::string& what);

inline bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// Splits `text` into lines (LF or CRLF), calling fn(lineNumber, line). Strips a UTF-8 BOM.
template <class Fn>
void forEachLine(std::string_view text, Fn&& fn) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  int lineNo = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (lineNo == INT_MAX) throw Error("file has too many lines");
    fn(++lineNo, line);
    pos = end + 1;
  }
}

/// Whitespace-separated tokens of `line`, up to a comment: a '#' at the start of a token.
void tokenize(std::string_view line, std::vector<std::string_view>& toks);

/// Strict number: the whole token must be a decimal floating-point number ("nan", "inf"
/// are numbers too; the callers reject non-finite values). Returns nullptr or a reason.
const char* parseNumber(std::string_view t, double& out);

/// Strict integer (optional sign). Returns false if the token is not an int.
bool parseInt(std::string_view t, long& out);

/// A finite number, or rg::Error "file:line: <what> 'tok' is not a number" / "non-finite ...".
double number(const std::string& file, int line, std::string_view tok, const char* what);

/// "r", "g" or "b".
const char* channelName(int i);

/// The material rules of RadGather (reflectance in [0,1), emission finite and >= 0). Returns ""
/// or what is wrong.
std::string checkMaterialValues(const RGB& kd, const RGB& ke);

/// Geometric camera rules. Returns "" or what is wrong.
std::string checkCamera(const Camera& c);

/// The "# radgather-camera eye X Y Z target X Y Z up X Y Z fovy DEG" comment, tokenised after
/// the '#' (t[0] == "radgather-camera"). Throws rg::Error naming file and line.
Camera parseCamera(const std::string& file, int line, const std::vector<std::string_view>& t);

}  // namespace detail
}  // namespace rg
