#pragma once
// The pieces of VTK XML writing shared by io/VtpWriter and io/SolutionFile: an output file that
// reports I/O errors, one ascii DataArray, and DataArrays in a raw appended block. Internal to io/.
#include "Error.h"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "the raw appended arrays are written as the machine holds them, and declared LittleEndian"
#endif

namespace rg::vtkxml {

/// An output file: throws rg::Error (I/O) if it cannot be opened, or, at done(), written.
struct Out {
  explicit Out(const std::string& p) : path(p), f(p) {
    if (!f) throw Error("cannot write '" + path + "'", ErrorKind::IO);
  }
  void done() {
    f.flush();
    if (!f) throw Error("error while writing '" + path + "'", ErrorKind::IO);
  }
  std::string path;
  std::ofstream f;
};

inline const char* kPolyDataHeader =
    "<?xml version=\"1.0\"?>\n"
    "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
    "  <PolyData>\n";
inline const char* kPolyDataFooter = "    </Piece>\n  </PolyData>\n</VTKFile>\n";
/// The footer of a file with an appended block: the block goes between the two.
inline const char* kPolyDataClose = "    </Piece>\n  </PolyData>\n";
inline const char* kFileClose = "</VTKFile>\n";

/// One ascii DataArray of n tuples of comps components, value(i, c) each: integers exactly,
/// floating-point values with `digits` significant digits (17 for an exact round trip).
template <class Fn>
void dataArray(std::ostream& o, const char* type, const char* name, int comps, size_t n, int digits, Fn value) {
  o << "        <DataArray type=\"" << type << "\" Name=\"" << name << "\" NumberOfComponents=\"" << comps
    << "\" NumberOfTuples=\"" << n << "\" format=\"ascii\">\n";
  char buf[40];
  for (size_t i = 0; i < n; ++i) {
    for (int c = 0; c < comps; ++c) {
      const auto v = value(i, c);
      if constexpr (std::is_integral_v<decltype(v)>)
        std::snprintf(buf, sizeof buf, "%lld ", static_cast<long long>(v));
      else
        std::snprintf(buf, sizeof buf, "%.*g ", digits, static_cast<double>(v));
      o << buf;
    }
    o << '\n';
  }
  o << "        </DataArray>\n";
}

template <class T> constexpr const char* typeName();
template <> constexpr const char* typeName<double>() { return "Float64"; }
template <> constexpr const char* typeName<float>() { return "Float32"; }
template <> constexpr const char* typeName<int64_t>() { return "Int64"; }
template <> constexpr const char* typeName<int32_t>() { return "Int32"; }
template <> constexpr const char* typeName<uint8_t>() { return "UInt8"; }

/// DataArrays whose values go in the file's raw appended block (VTK's format="appended" with
/// encoding="raw": per array a UInt64 byte count, then the values, little-endian): a tenth of the
/// ascii size for form factors, read back without parsing text. declare() writes an array's tag
/// with its offset in the block and keeps `value` (and what it refers to) until finish(), which
/// writes the block after the closing PolyData tag.
class Appended {
public:
  template <class T, class Fn>
  void declare(std::ostream& o, const char* name, int comps, size_t n, Fn value) {
    o << "        <DataArray type=\"" << typeName<T>() << "\" Name=\"" << name << "\" NumberOfComponents=\"" << comps
      << "\" NumberOfTuples=\"" << n << "\" format=\"appended\" offset=\"" << offset_ << "\"/>\n";
    const uint64_t bytes = uint64_t(n) * uint64_t(comps) * sizeof(T);
    offset_ += sizeof(uint64_t) + bytes;
    writers_.push_back([=](std::ostream& f) {
      f.write(reinterpret_cast<const char*>(&bytes), sizeof bytes);
      std::vector<T> buf;
      buf.reserve(size_t(1) << 14);
      for (size_t i = 0; i < n; ++i) {
        for (int c = 0; c < comps; ++c) buf.push_back(static_cast<T>(value(i, c)));
        if (buf.size() >= (size_t(1) << 14) || i + 1 == n) {
          f.write(reinterpret_cast<const char*>(buf.data()), std::streamsize(buf.size() * sizeof(T)));
          buf.clear();
        }
      }
    });
  }
  void finish(std::ostream& f) {
    f << "  <AppendedData encoding=\"raw\">\n   _";
    for (auto& w : writers_) w(f);
    f << "\n  </AppendedData>\n";
    writers_.clear();
  }

private:
  uint64_t offset_ = 0;
  std::vector<std::function<void(std::ostream&)>> writers_;
};

} // namespace rg::vtkxml
