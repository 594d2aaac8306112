// libFuzzer target: the EXR reader (readExr, over OpenEXR). Input: the whole file.
#include "FuzzInput.h"
#include "io/Image.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rg::fuzz::writeParts(rg::fuzz::dir(), data, size, {"image.exr"});
  rg::fuzz::expectCleanResult([&] { rg::readExr(path); });
  return 0;
}
