// libFuzzer target: the solution reader (readSolution: the .vtm, its hierarchy and links .vtp, and
// the restore of the solution from them). Input: s.vtm, then after a line "%%%"
// s_hierarchy.vtp, after another s_links.vtp (see FuzzInput.h).
#include "FuzzInput.h"
#include "io/SolutionFile.h"
#include "radiosity/Solution.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rg::fuzz::writeParts(rg::fuzz::dir(), data, size, {"s.vtm", "s_hierarchy.vtp", "s_links.vtp"});
  rg::fuzz::expectCleanResult([&] { rg::readSolution(path); });
  return 0;
}
