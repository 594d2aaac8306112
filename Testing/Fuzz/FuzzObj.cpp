// libFuzzer target: the OBJ reader with its MTL libraries and the scene checks (loadScene on a
// .obj: loadObj, then validateScene). Input: scene.obj, then after a line "%%%" a.mtl, after
// another b.mtl (see FuzzInput.h).
#include "FuzzInput.h"
#include "scene/Scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rg::fuzz::writeParts(rg::fuzz::dir(), data, size, {"scene.obj", "a.mtl", "b.mtl"});
  rg::fuzz::expectCleanResult([&] { rg::loadScene(path); });
  return 0;
}
