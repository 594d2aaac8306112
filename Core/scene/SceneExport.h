#pragma once
// Export of a meshed scene for an independent renderer: the exact patches the solver uses,
// triangulated, one binary PLY per material, plus a JSON description (materials, camera,
// bounds). The study (scripts/study) turns it into a Mitsuba 3 scene for ground truth.
#include "scene/Meshing.h"
#include "scene/Scene.h"
#include <optional>
#include <string>

namespace rg {

/// Writes DIR/scene.json and DIR/mat_<k>.ply (one per material with patches). Each triangle
/// keeps the patch's orientation: counter-clockwise around the patch normal, which is the
/// reflecting and emitting side; scene.json lists that normal per triangle, so a reader can
/// check the orientation it sees. Creates DIR if needed. Throws rg::Error on failure.
void exportScene(const std::string& dir, const PatchMesh& mesh, const std::optional<Camera>& camera);

} // namespace rg
