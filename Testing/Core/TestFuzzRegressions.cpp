// The inputs the fuzzers (Testing/Fuzz) found crashing, hanging or blowing up memory, each kept in
// its seed corpus (Testing/Fuzz/corpus/<target>/regress-*, replayed by every fuzz run) and
// checked here in the normal suite: each must give its clear rg::Error (input, or I/O for a
// missing include).
#include "Error.h"
#include "FuzzInput.h"
#include "TestScenes.h"
#include "io/Image.h"
#include "io/SolutionFile.h"
#include "radiosity/Solution.h"
#include "scene/Scene.h"
#include <gtest/gtest.h>
#include <cctype>
#include <fstream>
#include <iterator>

namespace {

struct Regression {
  const char* target;    ///< corpus/<target>/
  const char* file;
  const char* message;   ///< part of the expected error message
  rg::ErrorKind kind = rg::ErrorKind::Input;
};

const Regression kRegressions[] = {
    // readSolution took substr(npos) of the .vtm (std::out_of_range, not an rg::Error).
    {"solution", "regress-vtm-broken-dataset-tag.vtm", "block is not in a complete <DataSet"},
    // An offset of -1 was cast to size_t (undefined behaviour; UBSan: float-cast-overflow).
    {"solution", "regress-offsets-negative.vtm", "array 'offsets' value 0 is -1, not an integer in [0, "},
    // FirstChild INT_MAX: restore's range check computed firstChild + 3 (signed overflow), then
    // read the children out of bounds.
    {"solution", "regress-firstchild-intmax.vtm", "restore: element 0 has out-of-range indices"},
    // A 321-byte EXR whose channel list (chlist) is shorter than it declares: OpenEXR read on
    // from inside it and took "ox2i" as the 1.7 GB size of an attribute, and allocated it.
    {"exr", "regress-attribute-longer-than-file.exr", "corrupt file: attribute 'channels' (chlist, 160 bytes): its channels do not fill it"},
    // A preview attribute whose width x height x 4 overflowed readExr's own header check (UBSan:
    // signed overflow; the fuzz run replays it under UBSan).
    {"exr", "regress-preview-size-overflow.exr", "its pixels do not fill it"},
    // A preview attribute of fewer than 8 bytes at the end of the file: that check read its
    // width and height past the end (ASan; replayed by the fuzz run).
    {"exr", "regress-preview-shorter-than-8-bytes.exr", "its pixels do not fill it"},
    // A 493-byte EXR declaring 10000x10000 pixels: readExr allocated the 2.8 GB image first.
    {"exr", "regress-data-window-too-large-for-file.exr", "too many for a file of 493 bytes"},
    // Nested arrays repeating unknown entities and a face: 0.14 s in a Release build, over the
    // fuzzer's 10 s in its instrumented one under load (each repetition built its warning
    // again). Now a warning past the kept ones is only counted, and the fuzz target bounds the
    // entities read at 200,000. It ends at an include the corpus does not have.
    {"mgf", "regress-repeated-warnings-in-arrays.mgf", "cannot open include file", rg::ErrorKind::IO},
};

void load(const std::string& target, const std::string& file, const std::string& dir) {
  std::ifstream in(std::string(RG_FUZZ_CORPUS_DIR) + "/" + target + "/" + file, std::ios::binary);
  ASSERT_TRUE(in) << file;
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto* data = reinterpret_cast<const uint8_t*>(text.data());
  // The files each fuzz target writes (Testing/Fuzz/Fuzz*.cpp).
  if (target == "solution") {
    rg::readSolution(rg::fuzz::writeParts(dir, data, text.size(), {"s.vtm", "s_hierarchy.vtp", "s_links.vtp"}));
  } else if (target == "exr") {
    rg::readExr(rg::fuzz::writeParts(dir, data, text.size(), {"image.exr"}));
  } else if (target == "obj") {
    rg::loadScene(rg::fuzz::writeParts(dir, data, text.size(), {"scene.obj", "a.mtl", "b.mtl"}));
  } else if (target == "mgf") {
    rg::loadScene(rg::fuzz::writeParts(dir, data, text.size(), {"scene.mgf", "b.mgf", "c.mgf"}));
  } else {
    FAIL() << "unknown target " << target;
  }
}

}  // namespace

class FuzzRegressions : public ::testing::TestWithParam<Regression> {};

TEST_P(FuzzRegressions, GivesItsClearError) {
  const Regression& r = GetParam();
  rgtest::ScopedTempDir dir;
  try {
    load(r.target, r.file, dir.path());
    ADD_FAILURE() << r.file << ": no error";
  } catch (const rg::Error& e) {
    EXPECT_EQ(e.kind(), r.kind) << r.file << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(r.message), std::string::npos) << r.file << ": " << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << r.file << ": an exception other than rg::Error: " << e.what();
  }
}

// One test per input, named after its file (regress-offsets-negative.vtm: offsets_negative_vtm).
INSTANTIATE_TEST_SUITE_P(Inputs, FuzzRegressions, ::testing::ValuesIn(kRegressions),
                         [](const ::testing::TestParamInfo<Regression>& i) {
                           std::string n = std::string(i.param.file).substr(8);  // without "regress-"
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

// The seeds next to them still load: the checks refuse the broken inputs only.
TEST(FuzzSeeds, Load) {
  rgtest::ScopedTempDir dir;
  EXPECT_NO_THROW(load("solution", "two_quads.vtm", dir.path()));
  EXPECT_NO_THROW(load("solution", "two_quads_binary.vtm", dir.path()));
  EXPECT_NO_THROW(load("exr", "4x3_zip.exr", dir.path()));
  EXPECT_NO_THROW(load("obj", "cornell_box.obj", dir.path()));
  EXPECT_NO_THROW(load("mgf", "include_top.mgf", dir.path()));
}
