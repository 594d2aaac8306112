#include "vtkRGConvert.h"

#include "Error.h"
#include "io/SolutionFile.h"
#include "io/SolutionSchema.h"

#include <vtkAlgorithm.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>

#include <array>
#include <cmath>
#include <map>

namespace rgvtk {
namespace {

vtkSmartPointer<vtkDoubleArray> doubles(const char* name, int comps, vtkIdType n) {
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(comps);
  a->SetNumberOfTuples(n);
  return a;
}
vtkSmartPointer<vtkIntArray> ints(const char* name, vtkIdType n) {
  auto a = vtkSmartPointer<vtkIntArray>::New();
  a->SetName(name);
  a->SetNumberOfTuples(n);
  return a;
}
void setRGB(vtkDataArray* a, vtkIdType i, const rg::RGB& c) { a->SetTuple3(i, c.r, c.g, c.b); }
rg::RGB getRGB(vtkDataArray* a, vtkIdType i) {
  double t[3];
  a->GetTuple(i, t);
  return {t[0], t[1], t[2]};
}

/// A cell array by name with the given number of components, or nullptr if absent; a
/// present array with another component count is an error.
vtkDataArray* cellArray(vtkPolyData* pd, const char* name, int comps, bool required) {
  vtkDataArray* a = pd->GetCellData()->GetArray(name);
  if (!a) {
    if (required) throw rg::Error(std::string("input has no cell array '") + name + "'");
    return nullptr;
  }
  if (a->GetNumberOfComponents() != comps)
    throw rg::Error(std::string("cell array '") + name + "' has " +
                    std::to_string(a->GetNumberOfComponents()) + " components, expected " +
                    std::to_string(comps));
  if (a->GetNumberOfTuples() != pd->GetNumberOfCells())
    throw rg::Error(std::string("cell array '") + name + "' has the wrong number of tuples");
  return a;
}

/// Unshared double points, one polygon cell per entry.
void writePolygons(vtkPolyData* out, const std::vector<const rg::Polygon*>& polys) {
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  vtkNew<vtkCellArray> cells;
  vtkIdType n = 0;
  for (const rg::Polygon* p : polys) n += p->n;
  pts->SetNumberOfPoints(n);
  cells->AllocateExact(static_cast<vtkIdType>(polys.size()), n);
  vtkIdType k = 0;
  vtkIdType ids[4];
  for (const rg::Polygon* p : polys) {
    for (int j = 0; j < p->n; ++j) {
      pts->SetPoint(k, p->v[j].x, p->v[j].y, p->v[j].z);
      ids[j] = k++;
    }
    cells->InsertNextCell(p->n, ids);
  }
  out->SetPoints(pts);
  out->SetPolys(cells);
}

/// The i-th polygon of `pd` as an rg::Polygon (3 or 4 vertices).
rg::Polygon readPolygon(vtkPolyData* pd, vtkIdType cell) {
  vtkIdType npts;
  const vtkIdType* ids;
  pd->GetCellPoints(cell, npts, ids);
  if (npts != 3 && npts != 4)
    throw rg::Error("cell " + std::to_string(cell) + " has " + std::to_string(npts) +
                    " points: elements and patches are triangles or quads (run the mesher first)");
  rg::Polygon p;
  p.n = static_cast<int>(npts);
  for (int j = 0; j < p.n; ++j) {
    double x[3];
    pd->GetPoint(ids[j], x);
    p.v[j] = rg::Vec3(x[0], x[1], x[2]);
  }
  return p;
}

void requirePolygonsOnly(vtkPolyData* pd, const char* what) {
  if (pd->GetNumberOfVerts() || pd->GetNumberOfLines() || pd->GetNumberOfStrips())
    throw rg::Error(std::string(what) + " must contain polygons only");
}

} // namespace

// ---- scene ---------------------------------------------------------------------------------

void writeCamera(const rg::Camera& c, vtkFieldData* fd) {
  auto vec = [&](const char* name, const rg::Vec3& v) {
    auto a = doubles(name, 3, 1);
    a->SetTuple3(0, v.x, v.y, v.z);
    fd->AddArray(a);
  };
  vec(rg::schema::kCameraEye, c.eye);
  vec(rg::schema::kCameraTarget, c.target);
  vec(rg::schema::kCameraUp, c.up);
  auto f = doubles(rg::schema::kCameraFovY, 1, 1);
  f->SetValue(0, c.fovyDeg);
  fd->AddArray(f);
}

bool readCamera(vtkFieldData* fd, rg::Camera& c) {
  if (!fd) return false;
  vtkDataArray* e = fd->GetArray(rg::schema::kCameraEye);
  vtkDataArray* t = fd->GetArray(rg::schema::kCameraTarget);
  vtkDataArray* u = fd->GetArray(rg::schema::kCameraUp);
  vtkDataArray* f = fd->GetArray(rg::schema::kCameraFovY);
  if (!e || !t || !u || !f || e->GetNumberOfComponents() != 3 || t->GetNumberOfComponents() != 3 ||
      u->GetNumberOfComponents() != 3 || e->GetNumberOfTuples() < 1 || t->GetNumberOfTuples() < 1 ||
      u->GetNumberOfTuples() < 1 || f->GetNumberOfTuples() < 1)
    return false;
  double v[3];
  e->GetTuple(0, v);
  c.eye = rg::Vec3(v[0], v[1], v[2]);
  t->GetTuple(0, v);
  c.target = rg::Vec3(v[0], v[1], v[2]);
  u->GetTuple(0, v);
  c.up = rg::Vec3(v[0], v[1], v[2]);
  c.fovyDeg = f->GetComponent(0, 0);
  return true;
}

void sceneToPolyData(const rg::Scene& s, vtkPolyData* out) {
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(static_cast<vtkIdType>(s.vertices.size()));
  for (size_t i = 0; i < s.vertices.size(); ++i)
    pts->SetPoint(static_cast<vtkIdType>(i), s.vertices[i].x, s.vertices[i].y, s.vertices[i].z);
  vtkNew<vtkCellArray> polys;
  const auto n = static_cast<vtkIdType>(s.faces.size());
  auto rho = doubles(rg::schema::kReflectance, 3, n);
  auto le = doubles(rg::schema::kEmission, 3, n);
  auto mat = ints(rg::schema::kMaterialId, n);
  std::vector<vtkIdType> ids;
  for (vtkIdType i = 0; i < n; ++i) {
    const rg::Face& f = s.faces[i];
    ids.assign(f.vertices.begin(), f.vertices.end());
    polys->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
    const rg::Material& m = s.materials.at(f.material);
    setRGB(rho, i, m.reflectance);
    setRGB(le, i, m.emission);
    mat->SetValue(i, f.material);
  }
  out->SetPoints(pts);
  out->SetPolys(polys);
  out->GetCellData()->AddArray(rho);
  out->GetCellData()->AddArray(le);
  out->GetCellData()->AddArray(mat);
  vtkNew<vtkStringArray> names;
  names->SetName(rg::schema::kMaterialNames);
  for (const auto& m : s.materials) names->InsertNextValue(m.name);
  out->GetFieldData()->AddArray(names);
  if (s.camera) writeCamera(*s.camera, out->GetFieldData());
}

rg::Scene polyDataToScene(vtkPolyData* in, bool useArrays, const double defRho[3],
                          const double defLe[3], std::vector<long long>& cellIds, int& skipped) {
  rg::Scene s;
  s.source = "input polydata";
  const vtkIdType np = in->GetNumberOfPoints();
  s.vertices.resize(static_cast<size_t>(np));
  for (vtkIdType i = 0; i < np; ++i) {
    double x[3];
    in->GetPoint(i, x);
    s.vertices[i] = rg::Vec3(x[0], x[1], x[2]);
  }
  vtkDataArray* rho = useArrays ? cellArray(in, rg::schema::kReflectance, 3, false) : nullptr;
  vtkDataArray* le = useArrays ? cellArray(in, rg::schema::kEmission, 3, false) : nullptr;
  const rg::RGB dRho(defRho[0], defRho[1], defRho[2]);
  const rg::RGB dLe(defLe[0], defLe[1], defLe[2]);

  rg::MaterialInterner material(s.materials);

  skipped = static_cast<int>(in->GetNumberOfVerts() + in->GetNumberOfLines() + in->GetNumberOfStrips());
  const vtkIdType first = in->GetNumberOfVerts() + in->GetNumberOfLines();
  vtkCellArray* polys = in->GetPolys();
  cellIds.clear();
  if (polys) {
    vtkIdType npts;
    const vtkIdType* pts;
    vtkIdType k = 0;
    for (polys->InitTraversal(); polys->GetNextCell(npts, pts); ++k) {
      rg::Face f;
      f.vertices.assign(pts, pts + npts);
      const vtkIdType cell = first + k;
      f.material = material(rho ? getRGB(rho, cell) : dRho, le ? getRGB(le, cell) : dLe);
      s.faces.push_back(std::move(f));
      cellIds.push_back(cell);
    }
  }
  if (s.faces.empty()) throw rg::Error("mesher: the input has no polygons");
  if (s.materials.empty()) material(dRho, dLe);
  rg::validateScene(s);
  return s;
}

void patchesToPolyData(const rg::PatchMesh& m, const std::vector<long long>& cellIds, vtkPolyData* out) {
  std::vector<const rg::Polygon*> polys;
  for (const auto& p : m.patches) polys.push_back(&p.poly);
  writePolygons(out, polys);
  const auto n = static_cast<vtkIdType>(m.patches.size());
  auto rho = doubles(rg::schema::kReflectance, 3, n), le = doubles(rg::schema::kEmission, 3, n), nrm = doubles(rg::schema::kNormals, 3, n);
  auto area = doubles(rg::schema::kArea, 1, n);
  auto src = ints(rg::schema::kSourceFace, n), pid = ints(rg::schema::kPatchId, n);
  for (vtkIdType i = 0; i < n; ++i) {
    const rg::Patch& p = m.patches[i];
    const rg::Material& mat = m.materials.at(p.material);
    setRGB(rho, i, mat.reflectance);
    setRGB(le, i, mat.emission);
    nrm->SetTuple3(i, p.normal.x, p.normal.y, p.normal.z);
    area->SetValue(i, p.area);
    const size_t sf = static_cast<size_t>(p.sourceFace);
    src->SetValue(i, static_cast<int>(sf < cellIds.size() ? cellIds[sf] : p.sourceFace));
    pid->SetValue(i, static_cast<int>(i));
  }
  vtkCellData* cd = out->GetCellData();
  cd->AddArray(rho);
  cd->AddArray(le);
  cd->AddArray(src);
  cd->AddArray(pid);
  cd->AddArray(area);
  cd->SetNormals(nrm);
}

rg::PatchMesh polyDataToPatches(vtkPolyData* in) {
  requirePolygonsOnly(in, "radiosity: the input");
  const vtkIdType n = in->GetNumberOfCells();
  if (n == 0) throw rg::Error("radiosity: the input has no patches");
  vtkDataArray* rho = cellArray(in, rg::schema::kReflectance, 3, true);
  vtkDataArray* le = cellArray(in, rg::schema::kEmission, 3, true);
  vtkDataArray* nrm = cellArray(in, rg::schema::kNormals, 3, false);
  vtkDataArray* src = cellArray(in, rg::schema::kSourceFace, 1, false);
  rg::PatchMesh m;
  rg::MaterialInterner material(m.materials);
  for (vtkIdType i = 0; i < n; ++i) {
    rg::Patch p;
    p.poly = readPolygon(in, i);
    p.area = p.poly.area();
    if (nrm) {
      double v[3];
      nrm->GetTuple(i, v);
      p.normal = rg::Vec3(v[0], v[1], v[2]);
    } else {
      p.normal = p.poly.normal();
    }
    if (!(p.area > 0) || !(glm::length(p.normal) > 0.5))
      throw rg::Error("radiosity: patch " + std::to_string(i) + " is degenerate");
    const rg::RGB r = getRGB(rho, i), e = getRGB(le, i);
    for (int c = 0; c < 3; ++c) {
      if (!(r[c] >= 0 && r[c] < 1)) throw rg::Error("radiosity: patch " + std::to_string(i) + ": reflectance must be in [0,1)");
      if (!(e[c] >= 0) || !std::isfinite(e[c])) throw rg::Error("radiosity: patch " + std::to_string(i) + ": emission must be finite and >= 0");
    }
    p.material = material(r, e);
    p.sourceFace = src ? static_cast<int>(src->GetComponent(i, 0)) : static_cast<int>(i);
    for (int k = 0; k < p.poly.n; ++k) {
      for (int c = 0; c < 3; ++c)
        if (!std::isfinite(p.poly.v[k][c])) throw rg::Error("radiosity: patch " + std::to_string(i) + " has non-finite coordinates");
      m.bounds.extend(p.poly.v[k]);
    }
    m.patches.push_back(p);
  }
  m.report.inputFaces = m.report.patches = static_cast<int>(n);
  return m;
}

// ---- radiosity solution ----------------------------------------------------------------------

void leavesToPolyData(const rg::RadiositySolver& s, vtkPolyData* out) {
  const auto& el = s.elements();
  std::vector<int> leaves;
  for (size_t i = 0; i < el.size(); ++i)
    if (el[i].isLeaf()) leaves.push_back(static_cast<int>(i));
  std::vector<const rg::Polygon*> polys;
  for (int i : leaves) polys.push_back(&el[i].poly);
  writePolygons(out, polys);
  const auto n = static_cast<vtkIdType>(leaves.size());
  auto B = doubles(rg::schema::kRadiosity, 3, n), L = doubles(rg::schema::kRadiance, 3, n), rho = doubles(rg::schema::kReflectance, 3, n),
       le = doubles(rg::schema::kEmission, 3, n);
  auto pid = ints(rg::schema::kPatchId, n), lev = ints(rg::schema::kLevel, n), eid = ints(rg::schema::kElementId, n);
  for (vtkIdType i = 0; i < n; ++i) {
    const rg::Element& e = el[leaves[i]];
    setRGB(B, i, e.L * rg::kPi);
    setRGB(L, i, e.L);
    setRGB(rho, i, e.rho);
    setRGB(le, i, e.Le);
    pid->SetValue(i, e.patch);
    lev->SetValue(i, e.level);
    eid->SetValue(i, leaves[i]);
  }
  vtkCellData* cd = out->GetCellData();
  for (vtkDataArray* a : {static_cast<vtkDataArray*>(B), static_cast<vtkDataArray*>(L),
                          static_cast<vtkDataArray*>(rho), static_cast<vtkDataArray*>(le),
                          static_cast<vtkDataArray*>(pid), static_cast<vtkDataArray*>(lev),
                          static_cast<vtkDataArray*>(eid)})
    cd->AddArray(a);
  cd->SetActiveScalars(rg::schema::kRadiosity);
}

void linksToPolyData(const rg::RadiositySolver& s, vtkPolyData* out) {
  const auto& ln = s.links();
  const auto n = static_cast<vtkIdType>(ln.size());
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(2 * n);
  vtkNew<vtkCellArray> lines;
  lines->AllocateExact(n, 2 * n);
  auto F = doubles(rg::schema::kFormFactor, 1, n);
  vtkNew<vtkFloatArray> spread, vis;
  spread->SetName(rg::schema::kFormFactorSpread);
  spread->SetNumberOfTuples(n);
  vis->SetName(rg::schema::kVisibility);
  vis->SetNumberOfTuples(n);
  vtkNew<vtkUnsignedCharArray> cls, rays;
  cls->SetName(rg::schema::kVisClass);
  cls->SetNumberOfTuples(n);
  rays->SetName(rg::schema::kRays);
  rays->SetNumberOfTuples(n);
  auto rec = ints(rg::schema::kReceiver, n), src = ints(rg::schema::kSource, n);
  for (vtkIdType i = 0; i < n; ++i) {
    const rg::Link& l = ln[i];
    const rg::Vec3 a = s.solution().sourceCentroid(l.receiver), b = s.solution().sourceCentroid(l.source);
    pts->SetPoint(2 * i, a.x, a.y, a.z);
    pts->SetPoint(2 * i + 1, b.x, b.y, b.z);
    const vtkIdType ids[2] = {2 * i, 2 * i + 1};
    lines->InsertNextCell(2, ids);
    F->SetValue(i, l.F);
    spread->SetValue(i, l.Fspread);
    vis->SetValue(i, l.vis);
    cls->SetValue(i, static_cast<unsigned char>(l.cls));
    rays->SetValue(i, l.rays);
    rec->SetValue(i, l.receiver);
    src->SetValue(i, l.source);
  }
  out->SetPoints(pts);
  out->SetLines(lines);
  vtkCellData* cd = out->GetCellData();
  cd->AddArray(F);
  cd->AddArray(spread);
  cd->AddArray(vis);
  cd->AddArray(cls);
  cd->AddArray(rays);
  cd->AddArray(rec);
  cd->AddArray(src);
}

void hierarchyToPolyData(const rg::RadiositySolver& s, vtkPolyData* out) {
  const auto& el = s.elements();
  std::vector<const rg::Polygon*> polys;
  for (const auto& e : el) polys.push_back(&e.poly);
  writePolygons(out, polys);
  const auto n = static_cast<vtkIdType>(el.size());
  auto eid = ints(rg::schema::kElementId, n), par = ints(rg::schema::kParent, n), fc = ints(rg::schema::kFirstChild, n), lev = ints(rg::schema::kLevel, n),
       pid = ints(rg::schema::kPatchId, n), sfc = ints(rg::schema::kSourceFace, n);
  auto nrm = doubles(rg::schema::kNormals, 3, n), area = doubles(rg::schema::kArea, 1, n), rho = doubles(rg::schema::kReflectance, 3, n),
       le = doubles(rg::schema::kEmission, 3, n), L = doubles(rg::schema::kRadiance, 3, n), Lin = doubles(rg::schema::kIrradiance, 3, n),
       B = doubles(rg::schema::kRadiosity, 3, n);
  for (vtkIdType i = 0; i < n; ++i) {
    const rg::Element& e = el[i];
    eid->SetValue(i, static_cast<int>(i));
    par->SetValue(i, e.parent);
    fc->SetValue(i, e.firstChild);
    lev->SetValue(i, e.level);
    pid->SetValue(i, e.patch);
    sfc->SetValue(i, s.patchSourceFace(e.patch));
    nrm->SetTuple3(i, e.normal.x, e.normal.y, e.normal.z);
    area->SetValue(i, e.area);
    setRGB(rho, i, e.rho);
    setRGB(le, i, e.Le);
    setRGB(L, i, e.L);
    setRGB(Lin, i, e.Lin);
    setRGB(B, i, e.L * rg::kPi);
  }
  vtkCellData* cd = out->GetCellData();
  for (vtkDataArray* a : std::initializer_list<vtkDataArray*>{eid, par, fc, lev, pid, sfc, area, rho, le, L, Lin, B})
    cd->AddArray(a);
  if (s.solution().clustered())
  {
    auto ex = doubles(rg::schema::kExposure, 1, n);
    for (vtkIdType i = 0; i < n; ++i) ex->SetValue(i, s.solution().exposure(el[i].patch));
    cd->AddArray(ex);
  }
  cd->SetNormals(nrm);
}

void polyDataToSolution(vtkPolyData* h, vtkPolyData* lk, rg::PatchMesh& mesh,
                        std::vector<rg::Element>& elements, std::vector<rg::Link>& links, std::vector<double>& exposure) {
  if (!h || !lk) throw rg::Error("gather: the element hierarchy and the links are both required");
  requirePolygonsOnly(h, "gather: the element hierarchy");
  const vtkIdType n = h->GetNumberOfCells();
  if (n == 0) throw rg::Error("gather: the element hierarchy is empty");
  vtkDataArray* par = cellArray(h, rg::schema::kParent, 1, true);
  vtkDataArray* fc = cellArray(h, rg::schema::kFirstChild, 1, true);
  vtkDataArray* lev = cellArray(h, rg::schema::kLevel, 1, true);
  vtkDataArray* pid = cellArray(h, rg::schema::kPatchId, 1, true);
  vtkDataArray* rho = cellArray(h, rg::schema::kReflectance, 3, true);
  vtkDataArray* le = cellArray(h, rg::schema::kEmission, 3, true);
  vtkDataArray* L = cellArray(h, rg::schema::kRadiance, 3, true);
  vtkDataArray* Lin = cellArray(h, rg::schema::kIrradiance, 3, false);
  vtkDataArray* nrm = cellArray(h, rg::schema::kNormals, 3, false);
  vtkDataArray* area = cellArray(h, rg::schema::kArea, 1, false);
  vtkDataArray* eid = cellArray(h, rg::schema::kElementId, 1, false);

  elements.assign(static_cast<size_t>(n), rg::Element{});
  mesh = rg::PatchMesh{};
  for (vtkIdType i = 0; i < n; ++i) {
    if (eid && static_cast<vtkIdType>(eid->GetComponent(i, 0)) != i)
      throw rg::Error("gather: the element hierarchy is not in ElementId order (cell " + std::to_string(i) + ")");
    rg::Element& e = elements[i];
    e.poly = readPolygon(h, i);
    e.parent = static_cast<int>(par->GetComponent(i, 0));
    e.firstChild = static_cast<int>(fc->GetComponent(i, 0));
    e.level = static_cast<int>(lev->GetComponent(i, 0));
    e.patch = static_cast<int>(pid->GetComponent(i, 0));
    e.rho = getRGB(rho, i);
    e.Le = getRGB(le, i);
    e.L = getRGB(L, i);
    if (Lin) e.Lin = getRGB(Lin, i);
    if (nrm) {
      double v[3];
      nrm->GetTuple(i, v);
      e.normal = rg::Vec3(v[0], v[1], v[2]);
    } else {
      e.normal = e.poly.normal();
    }
    e.area = area ? area->GetComponent(i, 0) : e.poly.area();
  }
  // The patches are the level-0 elements, which come first and in order (Core: the one
  // definition of how a restored solution's mesh is rebuilt).
  std::vector<int> sourceFace;
  if (vtkDataArray* sf = cellArray(h, rg::schema::kSourceFace, 1, false))
    for (vtkIdType i = 0; i < n; ++i) sourceFace.push_back(static_cast<int>(sf->GetComponent(i, 0)));
  mesh = rg::meshOfElements(elements, sourceFace);
  exposure.clear();
  if (vtkDataArray* ex = cellArray(h, rg::schema::kExposure, 1, false))
    for (vtkIdType i = 0; i < n; ++i)
      if (elements[size_t(i)].parent < 0) exposure.push_back(ex->GetComponent(i, 0));

  if (lk->GetNumberOfCells() != lk->GetNumberOfLines())
    throw rg::Error("gather: the links must be line cells only");
  const vtkIdType m = lk->GetNumberOfCells();
  vtkDataArray* F = cellArray(lk, rg::schema::kFormFactor, 1, true);
  vtkDataArray* vis = cellArray(lk, rg::schema::kVisibility, 1, true);
  vtkDataArray* cls = cellArray(lk, rg::schema::kVisClass, 1, true);
  vtkDataArray* rec = cellArray(lk, rg::schema::kReceiver, 1, true);
  vtkDataArray* src = cellArray(lk, rg::schema::kSource, 1, true);
  vtkDataArray* spread = cellArray(lk, rg::schema::kFormFactorSpread, 1, false);
  vtkDataArray* rays = cellArray(lk, rg::schema::kRays, 1, false);
  links.assign(static_cast<size_t>(m), rg::Link{});
  for (vtkIdType i = 0; i < m; ++i) {
    rg::Link& l = links[i];
    l.receiver = static_cast<int32_t>(rec->GetComponent(i, 0));
    l.source = static_cast<int32_t>(src->GetComponent(i, 0));
    l.F = F->GetComponent(i, 0);
    l.vis = static_cast<float>(vis->GetComponent(i, 0));
    const int c = static_cast<int>(cls->GetComponent(i, 0));
    if (c < 0 || c > 2) throw rg::Error("gather: link " + std::to_string(i) + " has VisClass " + std::to_string(c));
    l.cls = static_cast<rg::VisClass>(c);
    if (spread) l.Fspread = static_cast<float>(spread->GetComponent(i, 0));
    if (rays) l.rays = static_cast<uint8_t>(rays->GetComponent(i, 0));
  }
}

// ---- images ------------------------------------------------------------------------------------

void setImageInformation(vtkInformation* info, int width, int height) {
  const int ext[6] = {0, width - 1, 0, height - 1, 0, 0};
  info->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), ext, 6);
  const double spacing[3] = {1, 1, 1}, origin[3] = {0, 0, 0};
  info->Set(vtkDataObject::SPACING(), spacing, 3);
  info->Set(vtkDataObject::ORIGIN(), origin, 3);
  vtkDataObject::SetPointDataActiveScalarInfo(info, VTK_FLOAT, 3);
}

void imageToVtk(const rg::Image& img, vtkImageData* out) {
  const int W = img.width, H = img.height;
  out->SetExtent(0, W - 1, 0, H - 1, 0, 0);
  const vtkIdType n = static_cast<vtkIdType>(W) * H;
  vtkNew<vtkFloatArray> L, se, spp;
  L->SetName("Radiance");
  L->SetNumberOfComponents(3);
  L->SetNumberOfTuples(n);
  se->SetName("StdError");
  se->SetNumberOfComponents(3);
  se->SetNumberOfTuples(n);
  spp->SetName("Samples");
  spp->SetNumberOfTuples(n);
  const bool hasSe = img.stdErr.size() == 3 * img.pixelCount();
  const bool hasN = img.samples.size() == img.pixelCount();
  for (int y = 0; y < H; ++y) {
    const int row = H - 1 - y;  // rg row 0 is the top; VTK's j = 0 is the bottom
    for (int x = 0; x < W; ++x) {
      const vtkIdType j = static_cast<vtkIdType>(y) * W + x;
      const float* c = img.rgbAt(x, row);
      L->SetTypedTuple(j, c);
      if (hasSe) se->SetTypedTuple(j, img.stdErrAt(x, row));
      else se->SetTuple3(j, 0, 0, 0);
      spp->SetValue(j, hasN ? img.samplesAt(x, row) : 0.f);
    }
  }
  vtkPointData* pd = out->GetPointData();
  pd->AddArray(L);
  pd->AddArray(se);
  pd->AddArray(spp);
  pd->SetActiveScalars("Radiance");
}

rg::Image vtkToImage(vtkImageData* in) {
  int ext[6];
  in->GetExtent(ext);
  const int W = ext[1] - ext[0] + 1, H = ext[3] - ext[2] + 1;
  if (W <= 0 || H <= 0 || ext[5] != ext[4]) throw rg::Error("the image must be 2-D and non-empty");
  vtkPointData* pd = in->GetPointData();
  vtkDataArray* L = pd->GetArray("Radiance");
  if (!L) L = pd->GetScalars();
  if (!L || L->GetNumberOfComponents() != 3)
    throw rg::Error("the image needs a 3-component point array 'Radiance' (or 3-component scalars)");
  vtkDataArray* se = pd->GetArray("StdError");
  vtkDataArray* spp = pd->GetArray("Samples");
  if (se && se->GetNumberOfComponents() != 3) se = nullptr;
  if (spp && spp->GetNumberOfComponents() != 1) spp = nullptr;
  rg::Image img(W, H);
  for (int y = 0; y < H; ++y) {
    const int row = H - 1 - y;
    for (int x = 0; x < W; ++x) {
      const vtkIdType j = static_cast<vtkIdType>(y) * W + x;
      double t[3];
      L->GetTuple(j, t);
      img.setRgb(x, row, static_cast<float>(t[0]), static_cast<float>(t[1]), static_cast<float>(t[2]));
      if (se) {
        se->GetTuple(j, t);
        float* p = img.stdErrAt(x, row);
        p[0] = static_cast<float>(t[0]);
        p[1] = static_cast<float>(t[1]);
        p[2] = static_cast<float>(t[2]);
      }
      if (spp) img.samplesAt(x, row) = static_cast<float>(spp->GetComponent(j, 0));
    }
  }
  return img;
}

// ---- errors -----------------------------------------------------------------------------------

void reportFailure(vtkAlgorithm* alg, const std::exception& e) {
  const auto* re = dynamic_cast<const rg::Error*>(&e);
  if (re && re->kind() == rg::ErrorKind::Aborted) {
    vtkWarningWithObjectMacro(alg, << e.what());
  } else {
    vtkErrorWithObjectMacro(alg, << e.what());
  }
}

// ---- progress -------------------------------------------------------------------------------

Progress::Progress(vtkAlgorithm* alg, double lo, double hi)
    : alg_(alg), lo_(lo), hi_(hi), thread_(std::this_thread::get_id()) {}

bool Progress::operator()(double f) {
  if (std::this_thread::get_id() == thread_) {
    const double p = lo_ + (hi_ - lo_) * std::min(1.0, std::max(0.0, f));
    if (p >= last_ + 1e-3 || p >= hi_) {  // at most ~1000 events per run
      last_ = p;
      alg_->UpdateProgress(p);
    }
  }
  return !alg_->GetAbortExecute();
}

} // namespace rgvtk
