// libFuzzer target: the MGF reader with the files it includes and the scene checks (loadScene on a
// .mgf: loadMgf, then validateScene). Input: scene.mgf, then after a line "%%%" b.mgf, after
// another c.mgf (see FuzzInput.h).
#include "FuzzInput.h"
#include "scene/Scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rg::fuzz::writeParts(rg::fuzz::dir(), data, size, {"scene.mgf", "b.mgf", "c.mgf"});
  rg::fuzz::expectCleanResult([&] { rg::loadScene(path); });
  return 0;
}
