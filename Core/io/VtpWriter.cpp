#include "io/VtpWriter.h"
#include "Error.h"
#include "io/SolutionSchema.h"
#include "io/VtkXml.h"
#include "radiosity/Solution.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

namespace rg {
namespace {

constexpr int kDigits = 9;  // for viewing; io/SolutionFile writes the exact solution

template <class Fn>
void dataArray(std::ostream& o, const char* type, const char* name, int comps, size_t n, Fn value) {
  vtkxml::dataArray(o, type, name, comps, n, kDigits, value);
}
} // namespace

void writeElementsVtp(const std::string& path, const RadiositySolution& s) {
  const auto& el = s.elements();
  std::vector<int> leaves;
  for (size_t i = 0; i < el.size(); ++i)
    if (el[i].isLeaf()) leaves.push_back(static_cast<int>(i));
  size_t npts = 0;
  for (int e : leaves) npts += el[e].poly.n;
  vtkxml::Out out(path);
  std::ofstream& f = out.f;
  f << vtkxml::kPolyDataHeader << "    <Piece NumberOfPoints=\"" << npts << "\" NumberOfPolys=\"" << leaves.size() << "\">\n"
    << "      <Points>\n";
  std::vector<Vec3> pts;
  pts.reserve(npts);
  for (int e : leaves)
    for (int k = 0; k < el[e].poly.n; ++k) pts.push_back(el[e].poly.v[k]);
  dataArray(f, "Float64", "Points", 3, pts.size(), [&](size_t i, int c) { return pts[i][c]; });
  f << "      </Points>\n      <Polys>\n";
  {
    std::vector<int64_t> conn, offs;
    int64_t o = 0;
    for (int e : leaves) {
      for (int k = 0; k < el[e].poly.n; ++k) conn.push_back(o + k);
      o += el[e].poly.n;
      offs.push_back(o);
    }
    dataArray(f, "Int64", "connectivity", 1, conn.size(), [&](size_t i, int) { return conn[i]; });
    dataArray(f, "Int64", "offsets", 1, offs.size(), [&](size_t i, int) { return offs[i]; });
  }
  f << "      </Polys>\n      <CellData Scalars=\"" << schema::kRadiosity << "\">\n";
  const size_t n = leaves.size();
  auto E = [&](size_t i) -> const Element& { return el[leaves[i]]; };
  dataArray(f, "Float64", schema::kRadiosity, 3, n, [&](size_t i, int c) { return kPi * E(i).L[c]; });
  dataArray(f, "Float64", schema::kRadiance, 3, n, [&](size_t i, int c) { return E(i).L[c]; });
  dataArray(f, "Float64", schema::kReflectance, 3, n, [&](size_t i, int c) { return E(i).rho[c]; });
  dataArray(f, "Float64", schema::kEmission, 3, n, [&](size_t i, int c) { return E(i).Le[c]; });
  dataArray(f, "Int32", schema::kPatchId, 1, n, [&](size_t i, int) { return E(i).patch; });
  dataArray(f, "Int32", schema::kLevel, 1, n, [&](size_t i, int) { return E(i).level; });
  dataArray(f, "Int32", schema::kElementId, 1, n, [&](size_t i, int) { return leaves[i]; });
  f << "      </CellData>\n" << vtkxml::kPolyDataFooter;
  out.done();
}

void writeLinksVtp(const std::string& path, const RadiositySolution& s) {
  const auto& ln = s.links();
  vtkxml::Out out(path);
  std::ofstream& f = out.f;
  f << vtkxml::kPolyDataHeader << "    <Piece NumberOfPoints=\"" << 2 * ln.size() << "\" NumberOfLines=\"" << ln.size() << "\">\n"
    << "      <Points>\n";
  dataArray(f, "Float64", "Points", 3, 2 * ln.size(), [&](size_t i, int c) {
    const Link& l = ln[i / 2];
    return (i % 2 == 0 ? s.sourceCentroid(l.receiver) : s.sourceCentroid(l.source))[c];
  });
  f << "      </Points>\n      <Lines>\n";
  dataArray(f, "Int64", "connectivity", 1, 2 * ln.size(), [&](size_t i, int) { return int64_t(i); });
  dataArray(f, "Int64", "offsets", 1, ln.size(), [&](size_t i, int) { return int64_t(2 * i + 2); });
  f << "      </Lines>\n      <CellData>\n";
  dataArray(f, "Float64", schema::kFormFactor, 1, ln.size(), [&](size_t i, int) { return ln[i].F; });
  dataArray(f, "Float32", schema::kVisibility, 1, ln.size(), [&](size_t i, int) { return ln[i].vis; });
  dataArray(f, "UInt8", schema::kVisClass, 1, ln.size(), [&](size_t i, int) { return int(ln[i].cls); });
  dataArray(f, "Int32", schema::kReceiver, 1, ln.size(), [&](size_t i, int) { return ln[i].receiver; });
  dataArray(f, "Int32", schema::kSource, 1, ln.size(), [&](size_t i, int) { return ln[i].source; });
  f << "      </CellData>\n" << vtkxml::kPolyDataFooter;
  out.done();
}

} // namespace rg
