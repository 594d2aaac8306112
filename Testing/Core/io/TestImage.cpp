// Tests of rg::Image I/O: bit-exact EXR round trip and its channel layout, reading foreign
// (HALF, R,G,B-only, offset data window) EXR files, error handling, the sRGB PNG preview,
// autoExposure and compare().
#include "io/Image.h"
#include "Error.h"
#include "TestScenes.h"

#include <gtest/gtest.h>

#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <ImathBox.h>
#include <half.h>

#include <png.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct ImageTempDir : rgtest::ScopedTempDir {
  ImageTempDir() : ScopedTempDir("radgather-image") {}
};

std::uint32_t bits(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

/// Random floats over the whole exponent range, both signs, plus special values.
float randomFloat(std::mt19937& rng) {
  std::uniform_real_distribution<float> mant(1.0f, 2.0f);
  std::uniform_int_distribution<int> expo(-149, 127);
  std::uniform_int_distribution<int> sign(0, 1);
  const float v = std::ldexp(mant(rng), expo(rng));
  return sign(rng) ? -v : v;
}

/// Reads an 8-bit RGB PNG with libpng; fails the test if it cannot.
std::vector<std::uint8_t> readPngRgb(const std::string& path, int& w, int& h) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  std::vector<std::uint8_t> out;
  if (!png_image_begin_read_from_file(&image, path.c_str())) {
    ADD_FAILURE() << "cannot open PNG " << path << ": " << image.message;
    return out;
  }
  image.format = PNG_FORMAT_RGB;
  w = int(image.width);
  h = int(image.height);
  out.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.data(), 0, nullptr)) {
    ADD_FAILURE() << "cannot read PNG " << path << ": " << image.message;
    out.clear();
  }
  png_image_free(&image);
  return out;
}

/// Message of the rg::Error that f() throws ("" and a test failure if none).
template <class F> std::string errorOf(F f) {
  try {
    f();
  } catch (const rg::Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a non-rg::Error exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "did not throw";
  return "";
}

rg::Image constant(int w, int h, float v) {
  rg::Image img(w, h);
  std::fill(img.rgb.begin(), img.rgb.end(), v);
  return img;
}

} // namespace

TEST(Image, ConstructorAndAccessors) {
  rg::Image img(4, 3);
  EXPECT_EQ(img.width, 4);
  EXPECT_EQ(img.height, 3);
  EXPECT_EQ(img.rgb.size(), 36u);
  EXPECT_EQ(img.stdErr.size(), 36u);
  EXPECT_EQ(img.samples.size(), 12u);
  for (float v : img.rgb) EXPECT_EQ(v, 0.0f);
  EXPECT_EQ(img.index(1, 2), 9u);
  img.setRgb(1, 2, 1.0f, 2.0f, 3.0f);
  EXPECT_EQ(img.rgb[27], 1.0f);
  EXPECT_EQ(img.rgb[29], 3.0f);
  img.samplesAt(3, 0) = 7.0f;
  EXPECT_EQ(img.samples[3], 7.0f);
  EXPECT_THROW(rg::Image(-1, 2), rg::Error);
}

TEST(Image, ExrRoundTripIsBitExact) {
  ImageTempDir dir;
  const std::string path = dir.file("roundtrip.exr");
  std::mt19937 rng(12345);
  rg::Image img(37, 23);
  for (auto* v : {&img.rgb, &img.stdErr, &img.samples})
    for (float& f : *v) f = randomFloat(rng);
  // Special values somewhere in each array.
  const float specials[] = {0.0f, -0.0f, std::numeric_limits<float>::denorm_min(),
                            std::numeric_limits<float>::min(), std::numeric_limits<float>::max(),
                            -std::numeric_limits<float>::max(),
                            std::numeric_limits<float>::infinity(), 1e-30f, 3e30f};
  for (std::size_t i = 0; i < sizeof specials / sizeof specials[0]; ++i) {
    img.rgb[5 * i] = specials[i];
    img.stdErr[7 * i + 1] = specials[i];
    img.samples[11 * i + 2] = specials[i];
  }
  rg::writeExr(path, img);
  const rg::Image back = rg::readExr(path);
  ASSERT_EQ(back.width, 37);
  ASSERT_EQ(back.height, 23);
  ASSERT_EQ(back.rgb.size(), img.rgb.size());
  ASSERT_EQ(back.stdErr.size(), img.stdErr.size());
  ASSERT_EQ(back.samples.size(), img.samples.size());
  int mismatches = 0;
  for (std::size_t i = 0; i < img.rgb.size(); ++i) {
    mismatches += bits(img.rgb[i]) != bits(back.rgb[i]);
    mismatches += bits(img.stdErr[i]) != bits(back.stdErr[i]);
  }
  for (std::size_t i = 0; i < img.samples.size(); ++i)
    mismatches += bits(img.samples[i]) != bits(back.samples[i]);
  EXPECT_EQ(mismatches, 0);

  // The file itself: exactly the 7 FLOAT channels, ZIP, software attribute, 37x23 at (0,0).
  Imf::InputFile in(path.c_str());
  const Imf::Header& h = in.header();
  std::set<std::string> names;
  for (auto it = h.channels().begin(); it != h.channels().end(); ++it) {
    names.insert(it.name());
    EXPECT_EQ(it.channel().type, Imf::FLOAT) << it.name();
  }
  const std::set<std::string> expected = {"R", "G", "B", "StdError.R", "StdError.G",
                                          "StdError.B", "Samples"};
  EXPECT_EQ(names, expected);
  EXPECT_EQ(h.compression(), Imf::ZIP_COMPRESSION);
  const auto* sw = h.findTypedAttribute<Imf::StringAttribute>("software");
  ASSERT_NE(sw, nullptr);
  EXPECT_EQ(sw->value(), "RadGather");
  EXPECT_EQ(h.dataWindow().min.x, 0);
  EXPECT_EQ(h.dataWindow().min.y, 0);
  EXPECT_EQ(h.dataWindow().max.x, 36);
  EXPECT_EQ(h.dataWindow().max.y, 22);
}

TEST(Image, ExrRowZeroIsTop) {
  // Row 0 of the Image is the first scanline (lowest y) of the file.
  ImageTempDir dir;
  const std::string path = dir.file("rows.exr");
  rg::Image img(2, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 2; ++x) img.setRgb(x, y, float(10 * y + x), 0, 0);
  rg::writeExr(path, img);
  Imf::InputFile in(path.c_str());
  std::vector<float> r(6, -1.0f);
  Imf::FrameBuffer fb;
  fb.insert("R", Imf::Slice(Imf::FLOAT, (char*)r.data(), sizeof(float), 2 * sizeof(float)));
  in.setFrameBuffer(fb);
  in.readPixels(0, 2);
  EXPECT_EQ(r, (std::vector<float>{0, 1, 10, 11, 20, 21}));
}

TEST(Image, ReadHalfRgbOnlyExr) {
  ImageTempDir dir;
  const std::string path = dir.file("half.exr");
  // Data window offset from the origin (including negative y) to check the pixel mapping.
  const Imath::Box2i display(Imath::V2i(0, 0), Imath::V2i(9, 9));
  const Imath::Box2i data(Imath::V2i(2, -3), Imath::V2i(6, 2));
  const int w = 5, h = 6;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> mant(1.0f, 2.0f);
  std::uniform_int_distribution<int> expo(-10, 12);
  std::vector<float> ref(3 * w * h);
  std::vector<half> px(3 * w * h);
  for (std::size_t i = 0; i < ref.size(); ++i) {
    ref[i] = std::ldexp(mant(rng), expo(rng));
    px[i] = half(ref[i]);
  }
  ref[0] = 0.0f;
  px[0] = half(0.0f);
  {
    Imf::Header header(display, data);
    for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::HALF));
    Imf::FrameBuffer fb;
    const char* names[3] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c)
      fb.insert(names[c], Imf::Slice::Make(Imf::HALF, px.data() + c, data, 3 * sizeof(half),
                                           3 * sizeof(half) * w));
    Imf::OutputFile out(path.c_str(), header);
    out.setFrameBuffer(fb);
    out.writePixels(h);
  }
  const rg::Image img = rg::readExr(path);
  ASSERT_EQ(img.width, w);
  ASSERT_EQ(img.height, h);
  const double eps = std::ldexp(1.0, -11);
  double worst = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const double rel = ref[i] == 0 ? std::fabs(img.rgb[i]) : std::fabs(img.rgb[i] - ref[i]) / ref[i];
    worst = std::max(worst, rel);
    // The value read is exactly the half that was stored.
    EXPECT_EQ(img.rgb[i], float(px[i])) << i;
  }
  EXPECT_LE(worst, eps);
  EXPECT_GT(worst, 0.0);  // half really was lossy: the conversion path was exercised
  for (float v : img.stdErr) EXPECT_EQ(v, 0.0f);
  for (float v : img.samples) EXPECT_EQ(v, 0.0f);
}

TEST(Image, ExrErrors) {
  ImageTempDir dir;
  // Missing file.
  const std::string missing = dir.file("missing.exr");
  EXPECT_NE(errorOf([&] { rg::readExr(missing); }).find(missing), std::string::npos);
  EXPECT_THROW(rg::readExr(missing), rg::Error);

  // A text file renamed .exr.
  const std::string text = dir.file("text.exr");
  { std::ofstream(text) << "this is not an OpenEXR file\n"; }
  EXPECT_THROW(rg::readExr(text), rg::Error);
  EXPECT_NE(errorOf([&] { rg::readExr(text); }).find(text), std::string::npos);

  // Writing into a directory that does not exist.
  const rg::Image img = constant(3, 2, 0.5f);
  const std::string noDir = dir.file("no/such/dir/out.exr");
  EXPECT_THROW(rg::writeExr(noDir, img), rg::Error);
  EXPECT_NE(errorOf([&] { rg::writeExr(noDir, img); }).find(noDir), std::string::npos);

  // Truncated file: valid header, missing pixel data.
  const std::string good = dir.file("good.exr");
  rg::Image big(37, 23);
  std::mt19937 rng(3);
  for (float& f : big.rgb) f = randomFloat(rng);
  rg::writeExr(good, big);
  const auto size = fs::file_size(good);
  const std::string cut = dir.file("cut.exr");
  fs::copy_file(good, cut);
  fs::resize_file(cut, size / 2);
  EXPECT_THROW(rg::readExr(cut), rg::Error);

  // A valid EXR without R/G/B (luminance only).
  const std::string lum = dir.file("lum.exr");
  {
    Imf::Header header(2, 2);
    header.channels().insert("Y", Imf::Channel(Imf::FLOAT));
    std::vector<float> y(4, 1.0f);
    Imf::FrameBuffer fb;
    fb.insert("Y", Imf::Slice(Imf::FLOAT, (char*)y.data(), sizeof(float), 2 * sizeof(float)));
    Imf::OutputFile out(lum.c_str(), header);
    out.setFrameBuffer(fb);
    out.writePixels(2);
  }
  EXPECT_NE(errorOf([&] { rg::readExr(lum); }).find("\"R\""), std::string::npos);

  // Zero-size and inconsistent images are not written.
  EXPECT_THROW(rg::writeExr(dir.file("empty.exr"), rg::Image(0, 5)), rg::Error);
  rg::Image bad(3, 2);
  bad.rgb.pop_back();
  EXPECT_THROW(rg::writeExr(dir.file("bad.exr"), bad), rg::Error);
  bad = rg::Image(3, 2);
  bad.stdErr.resize(5);
  EXPECT_THROW(rg::writeExr(dir.file("bad.exr"), bad), rg::Error);
  EXPECT_FALSE(fs::exists(dir.file("bad.exr")));

  // Empty stdErr/samples are allowed and written as zeros.
  rg::Image rgbOnly;
  rgbOnly.width = 2;
  rgbOnly.height = 1;
  rgbOnly.rgb = {1, 2, 3, 4, 5, 6};
  rg::writeExr(dir.file("rgbonly.exr"), rgbOnly);
  const rg::Image back = rg::readExr(dir.file("rgbonly.exr"));
  EXPECT_EQ(back.rgb, rgbOnly.rgb);
  EXPECT_EQ(back.stdErr, std::vector<float>(6, 0.0f));
  EXPECT_EQ(back.samples, std::vector<float>(2, 0.0f));
}

TEST(Image, PngSrgbEncoding) {
  ImageTempDir dir;
  const std::string path = dir.file("ramp.png");
  rg::Image img(4, 1);
  const float values[4] = {0.0f, 0.0031308f, 0.5f, 1.0f};
  for (int x = 0; x < 4; ++x) img.setRgb(x, 0, values[x], values[x], values[x]);
  rg::writePng(path, img, 0);
  int w = 0, h = 0;
  const std::vector<std::uint8_t> px = readPngRgb(path, w, h);
  ASSERT_EQ(w, 4);
  ASSERT_EQ(h, 1);
  ASSERT_EQ(px.size(), 12u);
  const int expected[4] = {0, 10, 188, 255};
  for (int x = 0; x < 4; ++x)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(int(px[3 * x + c]), expected[x]) << x << "," << c;

  // The expected numbers are the formula's.
  EXPECT_EQ(std::lround(255 * 0.0031308 * 12.92), 10);
  EXPECT_EQ(std::lround(255 * (1.055 * std::pow(0.5, 1 / 2.4) - 0.055)), 188);
}

TEST(Image, PngExposureAndBadPixels) {
  ImageTempDir dir;
  const std::string path = dir.file("exposure.png");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  rg::Image img(3, 2);
  img.setRgb(0, 0, 0.25f, 0.5f, 0.0015654f);  // doubled: 0.5, 1.0, 0.0031308
  img.setRgb(1, 0, nan, 0.5f, 0.5f);          // NaN anywhere -> black pixel
  img.setRgb(2, 0, -1.0f, 0.5f, inf);         // Inf -> black pixel
  img.setRgb(0, 1, -0.5f, 0.25f, 10.0f);      // negative -> 0, >1 clamps
  img.setRgb(1, 1, -inf, 0.0f, 0.0f);
  img.setRgb(2, 1, 0.1f, 0.1f, 0.1f);
  rg::writePng(path, img, 1.0);
  int w = 0, h = 0;
  const std::vector<std::uint8_t> px = readPngRgb(path, w, h);
  ASSERT_EQ(w, 3);
  ASSERT_EQ(h, 2);
  const std::vector<std::uint8_t> expected = {188, 255, 10,  0, 0, 0,  0, 0, 0,
                                              0,   188, 255, 0, 0, 0,  124, 124, 124};
  // 0.2 -> 1.055*0.2^(1/2.4)-0.055 = 0.48453 -> 123.56 -> 124
  EXPECT_EQ(px, expected);

  // Exposure 0 of the same first pixel: 0.25 -> 137, 0.5 -> 188.
  rg::writePng(path, img, 0.0);
  const std::vector<std::uint8_t> px0 = readPngRgb(path, w, h);
  ASSERT_EQ(px0.size(), 18u);
  EXPECT_EQ(int(px0[0]), 137);
  EXPECT_EQ(int(px0[1]), 188);

  // Errors.
  EXPECT_THROW(rg::writePng(dir.file("no/dir/x.png"), img), rg::Error);
  EXPECT_THROW(rg::writePng(dir.file("e.png"), rg::Image(0, 0)), rg::Error);
  EXPECT_THROW(rg::writePng(dir.file("e.png"), img, std::nan("")), rg::Error);
}

TEST(Image, AutoExposure) {
  EXPECT_EQ(rg::autoExposure(constant(8, 8, 0.25f)), 2.0);
  EXPECT_EQ(rg::autoExposure(constant(8, 8, 0.0f)), 0.0);
  EXPECT_EQ(rg::autoExposure(rg::Image()), 0.0);
  EXPECT_EQ(rg::autoExposure(constant(3, 1, 4.0f)), -2.0);

  // 99 pixels at 0.5 and one very bright outlier: the 99th percentile ignores it -> 1 stop.
  rg::Image outlier = constant(10, 10, 0.5f);
  outlier.setRgb(9, 9, 1000.0f, 1000.0f, 1000.0f);
  EXPECT_EQ(rg::autoExposure(outlier), 1.0);

  // Only a single lit pixel among many black ones: falls back to the brightest (0.125 -> 3).
  rg::Image spot(20, 20);
  spot.setRgb(3, 4, 0.125f, 0.125f, 0.125f);
  EXPECT_EQ(rg::autoExposure(spot), 3.0);

  // Green only: luminance 0.7152 * 1.
  rg::Image green(2, 2);
  for (int i = 0; i < 4; ++i) green.rgb[3 * i + 1] = 1.0f;
  EXPECT_DOUBLE_EQ(rg::autoExposure(green), -std::log2(0.7152));

  // NaN pixels are ignored.
  rg::Image withNan = constant(4, 4, 0.25f);
  withNan.rgb[0] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(rg::autoExposure(withNan), 2.0);
}

TEST(Image, Compare) {
  rg::Image a(2, 1), b(2, 1);
  a.rgb = {0, 1, 2, 3, 4, 5};
  b.rgb = {1, 1, 1, 1, 1, 1};
  // differences -1, 0, 1, 2, 3, 4
  const rg::ImageDiff d = rg::compare(a, b);
  EXPECT_DOUBLE_EQ(d.rmse, std::sqrt(31.0 / 6.0));  // 2.27303...
  EXPECT_NEAR(d.rmse, 2.2730302828309759, 1e-12);
  EXPECT_DOUBLE_EQ(d.meanAbs, 11.0 / 6.0);
  EXPECT_EQ(d.maxAbs, 4.0);
  EXPECT_DOUBLE_EQ(d.meanRel, 11.0 / 1.01 / 6.0);

  const rg::ImageDiff same = rg::compare(a, a);
  EXPECT_EQ(same.rmse, 0.0);
  EXPECT_EQ(same.maxAbs, 0.0);
  EXPECT_EQ(same.meanRel, 0.0);

  EXPECT_THROW(rg::compare(a, rg::Image(1, 2)), rg::Error);
  EXPECT_THROW(rg::compare(a, rg::Image(3, 1)), rg::Error);

  rg::Image n = a;
  n.rgb[2] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(std::isnan(rg::compare(n, b).rmse));
  EXPECT_TRUE(std::isnan(rg::compare(n, b).maxAbs));
}
