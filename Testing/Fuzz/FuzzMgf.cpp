// libFuzzer target: the MGF reader with the files it includes and the scene checks (loadMgf, which
// ends with validateScene). Input: scene.mgf, then after a line "%%%" b.mgf, after another c.mgf
// (see FuzzInput.h). The bounds on repetition are lowered from loadMgf's defaults (10 M faces,
// 50 M entities, seconds of work in an instrumented build): nested arrays reach any bound from a
// few hundred bytes, and the fuzzer is to explore the parser, not to time the repetition (at
// 200,000 entities it ran 47 inputs a second; MgfErrors.RepetitionIsBounded tests the bounds).
#include "FuzzInput.h"
#include "scene/Scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rg::fuzz::writeParts(rg::fuzz::dir(), data, size, {"scene.mgf", "b.mgf", "c.mgf"});
  rg::MgfLimits limits;
  limits.maxFaces = 10000;
  limits.maxEntities = 20000;
  rg::fuzz::expectCleanResult([&] { rg::loadMgf(path, rg::kMgfCircleSegments, limits); });
  return 0;
}
