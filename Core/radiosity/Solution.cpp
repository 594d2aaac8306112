#include "radiosity/Solution.h"
#include "Error.h"
#include "geometry/RayScene.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace rg {

RadiositySolution::RadiositySolution(const PatchMesh& mesh) : mesh_(&mesh) {}

std::shared_ptr<const RayScene> makeRayScene(const PatchMesh& mesh) {
  std::vector<Polygon> polys;
  polys.reserve(mesh.patches.size());
  for (const Patch& p : mesh.patches) polys.push_back(p.poly);
  return std::make_shared<const RayScene>(polys);
}

void RadiositySolution::buildIndex() {
  std::stable_sort(links_.begin(), links_.end(),
                   [](const Link& a, const Link& b) { return a.receiver < b.receiver; });
  linkOffset_.assign(elements_.size() + 1, 0);
  for (const Link& l : links_) linkOffset_[l.receiver + 1]++;
  for (size_t i = 0; i < elements_.size(); ++i) linkOffset_[i + 1] += linkOffset_[i];
}

RadiositySolution RadiositySolution::restore(const PatchMesh& mesh, std::vector<Element> el, std::vector<Link> links) {

  const int P = static_cast<int>(mesh.patches.size());
  const int n = static_cast<int>(el.size());
  if (n < P) throw Error("restore: fewer elements than patches");
  for (int i = 0; i < n; ++i) {
    const Element& e = el[i];
    if ((i < P) != (e.parent < 0)) throw Error("restore: element " + std::to_string(i) + " has a wrong parent");
    if (e.parent >= n || (e.firstChild >= 0 && (e.firstChild + 3 >= n || e.firstChild <= i)) ||
        e.patch < 0 || e.patch >= P)
      throw Error("restore: element " + std::to_string(i) + " has out-of-range indices");
    if (e.poly.n != 3 && e.poly.n != 4) throw Error("restore: element " + std::to_string(i) + " is not a triangle or quad");
    if (e.firstChild >= 0)
      for (int k = 0; k < 4; ++k)
        if (el[e.firstChild + k].parent != i) throw Error("restore: children of element " + std::to_string(i) + " disagree");
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(e.L[c]) || !std::isfinite(e.Le[c]) || !std::isfinite(e.rho[c]))
        throw Error("restore: element " + std::to_string(i) + " has non-finite values");
  }
  for (const Link& l : links)
    if (l.receiver < 0 || l.receiver >= n || l.source < 0 || l.source >= n || !std::isfinite(l.F) ||
        !(l.vis >= 0 && l.vis <= 1))
      throw Error("restore: a link has invalid endpoints or values");
  RadiositySolution s(mesh);
  s.elements_ = std::move(el);
  s.links_ = std::move(links);
  s.buildIndex();
  s.rays_ = makeRayScene(mesh);
  return s;
}

} // namespace rg
