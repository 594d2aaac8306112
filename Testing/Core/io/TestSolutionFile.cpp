// The solution reader (io/SolutionFile) on corrupt files: each corruption is a clear rg::Error
// that names the file and what is wrong, never a crash, a silent NaN or a silently wrong value.
#include "Error.h"
#include "io/SolutionFile.h"
#include "radiosity/Radiosity.h"
#include "scene/Meshing.h"
#include "TestScenes.h"
#include <gtest/gtest.h>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <cstring>
#include <sstream>

using namespace rg;
using namespace rgtest;
namespace fs = std::filesystem;

namespace {

std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
void spit(const std::string& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

// Replaces the first occurrence of `from` after `anchor` (both must exist).
std::string replaceAfter(std::string s, const std::string& anchor, const std::string& from, const std::string& to) {
  const size_t a = s.find(anchor);
  EXPECT_NE(a, std::string::npos) << anchor;
  const size_t b = s.find(from, a);
  EXPECT_NE(b, std::string::npos) << from;
  return s.replace(b, from.size(), to);
}

class SolutionFileErrors : public ::testing::Test {
protected:
  virtual SolutionFormat format() const { return SolutionFormat::Ascii; }
  void SetUp() override {
    Scene s;
    const int w = addMaterial(s, RGB(0.5), RGB(0.0)), lamp = addMaterial(s, RGB(0.5), RGB(1.0));
    const int mats[6] = {w, w, lamp, w, w, w};
    s = closedBox(1.0, Vec3(0.0), mats, s);
    mesh_ = meshScene(s, MeshOptions{});
    RadiosityOptions o;
    o.eps = 1e-2;
    RadiositySolver solver(mesh_, o);
    solver.solve();
    writeSolution(dir_.path() + "/good.vtm", solver.solution(), std::nullopt, format());
    hierarchy_ = slurp(dir_.path() + "/good_hierarchy.vtp");
    links_ = slurp(dir_.path() + "/good_links.vtp");
  }
  // Writes a copy of the solution named `name` with the given file texts; returns the error of
  // reading it ("" if it reads).
  std::string readBack(const std::string& name, const std::string& h, const std::string& l) {
    const std::string vtm = dir_.path() + "/" + name + ".vtm";
    std::string m = slurp(dir_.path() + "/good.vtm");
    for (const char* suffix : {"_hierarchy.vtp", "_links.vtp"}) {
      const std::string from = std::string("good") + suffix;
      m.replace(m.find(from), from.size(), name + suffix);
    }
    spit(vtm, m);
    spit(dir_.path() + "/" + name + "_hierarchy.vtp", h);
    spit(dir_.path() + "/" + name + "_links.vtp", l);
    try {
      readSolution(vtm);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }
  PatchMesh mesh_;
  ScopedTempDir dir_;
  std::string hierarchy_, links_;
};

#define EXPECT_CONTAINS(hay, needle) EXPECT_NE((hay).find(needle), std::string::npos) << (hay)

// The same, written as radgather writes by default: the values in a raw appended block.
class BinarySolutionFileErrors : public SolutionFileErrors {
protected:
  SolutionFormat format() const override { return SolutionFormat::Binary; }
  // Where array `name`'s values start in `text` (after its UInt64 byte count).
  static size_t valuesOf(const std::string& text, const std::string& name) {
    const size_t tag = text.find("Name=\"" + name + "\"");
    EXPECT_NE(tag, std::string::npos) << name;
    const size_t o = text.find("offset=\"", tag) + 8;
    const size_t data = text.find('_', text.find("<AppendedData")) + 1;
    return data + std::stoull(text.substr(o, text.find('"', o) - o)) + 8;
  }
};

}  // namespace

TEST_F(SolutionFileErrors, TheGoodFileReads) { EXPECT_EQ(readBack("copy", hierarchy_, links_), ""); }

TEST_F(SolutionFileErrors, Truncated) {
  EXPECT_CONTAINS(readBack("cut", hierarchy_.substr(0, hierarchy_.size() / 2), links_), "cut_hierarchy.vtp");
  EXPECT_CONTAINS(readBack("cutl", hierarchy_, links_.substr(0, links_.size() / 3)), "cutl_links.vtp");
  EXPECT_NE(readBack("empty", "", links_), "");
}

// A type other than the one radgather writes: reals declared as integers and the other way round.
TEST_F(SolutionFileErrors, WrongTypes) {
  EXPECT_CONTAINS(readBack("t1", replaceAfter(hierarchy_, "<Points>", "Float64", "Int32"), links_), "'Points' has type 'Int32'");
  EXPECT_CONTAINS(readBack("t2", hierarchy_, replaceAfter(links_, "<CellData>", "Float64", "Int64")), "'FormFactor' has type 'Int64'");
  const std::string parentInt = "type=\"Int32\" Name=\"Parent\"";
  ASSERT_NE(hierarchy_.find(parentInt), std::string::npos);
  EXPECT_CONTAINS(readBack("t3", replaceAfter(hierarchy_, "", parentInt, "type=\"Float64\" Name=\"Parent\""), links_),
                  "'Parent' has type 'Float64'");
  EXPECT_CONTAINS(readBack("t4", replaceAfter(hierarchy_, "<Points>", "Float64", "String"), links_), "'String'");
}

// Values no solution holds: NaN, infinity, garbage tokens, fractions and overflows in index arrays.
TEST_F(SolutionFileErrors, BadValues) {
  auto firstValueOf = [](const std::string& text, const std::string& array, const std::string& value) {
    std::string s = text;
    const size_t a = s.find("Name=\"" + array + "\"");
    EXPECT_NE(a, std::string::npos) << array;
    const size_t b = s.find('>', a) + 1;
    return s.insert(b, " " + value + " ");
  };
  EXPECT_CONTAINS(readBack("v1", firstValueOf(hierarchy_, "Area", "nan"), links_), "'nan', which is not a finite number");
  EXPECT_CONTAINS(readBack("v2", firstValueOf(hierarchy_, "Radiance", "1e999"), links_), "not a finite number");
  EXPECT_CONTAINS(readBack("v3", firstValueOf(hierarchy_, "Radiance", "0.5abc"), links_), "'0.5abc'");
  EXPECT_CONTAINS(readBack("v4", hierarchy_, firstValueOf(links_, "Receiver", "0.5")), "not an int32 integer");
  EXPECT_CONTAINS(readBack("v5", hierarchy_, firstValueOf(links_, "Source", "4294967296")), "not an int32 integer");
  // Binary bytes come back escaped, not raw.
  const std::string e = readBack("v6", firstValueOf(hierarchy_, "Area", "\x01\xff"), links_);
  EXPECT_CONTAINS(e, "\\x01\\xff");
  EXPECT_EQ(e.find('\x01'), std::string::npos);
}

TEST_F(SolutionFileErrors, MissingOrWrongSizedArrays) {
  std::string noRadiance = hierarchy_;
  const size_t a = noRadiance.find("Name=\"Radiance\"");
  ASSERT_NE(a, std::string::npos);
  noRadiance.replace(a, 15, "Name=\"Radiancx\"");
  EXPECT_CONTAINS(readBack("m1", noRadiance, links_), "no array 'Radiance'");
  std::string shortArea = hierarchy_;
  const size_t b = shortArea.find('>', shortArea.find("Name=\"Area\"")) + 1;
  const size_t c = shortArea.find_first_of(" \n", shortArea.find_first_not_of(" \n", b));
  shortArea.erase(b, c - b);  // one value fewer
  EXPECT_CONTAINS(readBack("m2", shortArea, links_), "'Area' has the wrong size");
  // One link's source more than there are links.
  EXPECT_CONTAINS(readBack("m3", hierarchy_, replaceAfter(links_, "Name=\"Source\"", ">", "> 3 ")),
                  "'Source' has the wrong size");
  // A device as the solution or as one of its files (it would be read forever).
  for (const std::string& vtm : {std::string("/dev/zero"), dir_.path() + "/dev.vtm"}) {
    if (vtm != "/dev/zero")
      spit(vtm, replaceAfter(slurp(dir_.path() + "/good.vtm"), "", "good_links.vtp", "/dev/zero"));
    try {
      readSolution(vtm);
      ADD_FAILURE() << "read " << vtm;
    } catch (const Error& err) {
      EXPECT_CONTAINS(std::string(err.what()), "not a regular file");
    }
  }
  // The multiblock file names a block whose file is missing.
  spit(dir_.path() + "/nolinks.vtm", replaceAfter(slurp(dir_.path() + "/good.vtm"), "", "good_links.vtp", "gone.vtp"));
  try {
    readSolution(dir_.path() + "/nolinks.vtm");
    ADD_FAILURE() << "read a solution without its links file";
  } catch (const Error& err) {
    EXPECT_CONTAINS(std::string(err.what()), "gone.vtp");
    EXPECT_EQ(err.kind(), ErrorKind::IO);
  }
}

TEST_F(BinarySolutionFileErrors, TheGoodFileReadsAndIsBinary) {
  EXPECT_EQ(readBack("copy", hierarchy_, links_), "");
  EXPECT_CONTAINS(links_, "format=\"appended\"");
  EXPECT_CONTAINS(links_, "<AppendedData encoding=\"raw\">");
}

TEST_F(BinarySolutionFileErrors, TruncatedOrPastTheEnd) {
  EXPECT_CONTAINS(readBack("cut", hierarchy_, links_.substr(0, links_.size() * 2 / 3)), "cut_links.vtp");
  EXPECT_CONTAINS(readBack("cut2", hierarchy_.substr(0, hierarchy_.size() - 200), links_), "past the end of the file");
  EXPECT_CONTAINS(readBack("head", hierarchy_.substr(0, hierarchy_.find("<AppendedData") + 20), links_), "truncated");
  // An offset beyond the file, and one whose byte count claims more than is left.
  std::string far = links_;
  const size_t o = far.find("offset=\"", far.find("Name=\"Source\"")) + 8;
  far.replace(o, far.find('"', o) - o, "99999999999");
  EXPECT_CONTAINS(readBack("far", hierarchy_, far), "'Source': its data lies past the end of the file");
  std::string big = links_;
  const size_t count = valuesOf(big, "Receiver") - 8;
  const uint64_t huge = uint64_t(1) << 40;
  big.replace(count, 8, reinterpret_cast<const char*>(&huge), 8);
  EXPECT_CONTAINS(readBack("big", hierarchy_, big), "'Receiver': its data runs past the end of the file");
}

TEST_F(BinarySolutionFileErrors, BadValuesAndEncodings) {
  std::string nan = hierarchy_;
  const double q = std::numeric_limits<double>::quiet_NaN();
  nan.replace(valuesOf(nan, "Area"), 8, reinterpret_cast<const char*>(&q), 8);
  EXPECT_CONTAINS(readBack("nan", nan, links_), "'Area' holds 'nan' (value 0), which is not a finite number");
  std::string neg = links_;
  const int32_t bad = -7;
  neg.replace(valuesOf(neg, "Source"), 4, reinterpret_cast<const char*>(&bad), 4);
  EXPECT_NE(readBack("neg", hierarchy_, neg), "");
  EXPECT_CONTAINS(readBack("b64", hierarchy_, replaceAfter(links_, "<AppendedData", "raw", "base64")), "not raw");
  EXPECT_CONTAINS(readBack("big-endian", hierarchy_, replaceAfter(links_, "", "LittleEndian", "BigEndian")),
                  "little-endian");
  // A partial tuple: the byte count of the 3-component normals one value short.
  std::string part = hierarchy_;
  const size_t count = valuesOf(part, "Normals") - 8;
  uint64_t bytes;
  std::memcpy(&bytes, part.data() + count, 8);
  bytes -= 8;
  part.replace(count, 8, reinterpret_cast<const char*>(&bytes), 8);
  EXPECT_CONTAINS(readBack("part", part, links_), "'Normals' has a partial tuple");
}
