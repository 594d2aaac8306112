#pragma once
// The pieces of VTK XML (ascii) writing shared by io/VtpWriter and io/SolutionFile: an output
// file that reports I/O errors, and one DataArray. Internal to io/.
#include "Error.h"

#include <cstdio>
#include <fstream>
#include <string>
#include <type_traits>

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

} // namespace rg::vtkxml
