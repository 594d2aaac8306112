// Image I/O of the final gather: OpenEXR (C++ API of OpenEXR 3.1), sRGB PNG previews
// (libpng simplified API), auto exposure and image comparison.
#include "io/Image.h"
#include "Error.h"

#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <ImathBox.h>

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <new>

namespace rg {

namespace {

constexpr const char* kRgbNames[3] = {"R", "G", "B"};
constexpr const char* kStdErrNames[3] = {"StdError.R", "StdError.G", "StdError.B"};
constexpr const char* kSamplesName = "Samples";
/// Upper bound on the pixel count accepted from a file header (guards against corrupt sizes).
constexpr std::int64_t kMaxPixels = std::int64_t(1) << 28;

std::string quoted(const std::string& path) { return "'" + path + "'"; }

/// Checks that the arrays of img agree with its size; stdErr/samples may also be empty
/// when allowEmptyExtras is set.
void checkConsistent(const Image& img, const char* where, const std::string& path,
                     bool allowEmptyExtras) {
  const std::string ctx = std::string(where) + (path.empty() ? "" : " " + quoted(path));
  if (img.width < 0 || img.height < 0)
    throw Error(ctx + ": negative image size " + std::to_string(img.width) + "x" +
                std::to_string(img.height));
  const std::size_t n = img.pixelCount();
  if (img.rgb.size() != 3 * n)
    throw Error(ctx + ": rgb holds " + std::to_string(img.rgb.size()) + " floats, expected " +
                std::to_string(3 * n) + " for " + std::to_string(img.width) + "x" +
                std::to_string(img.height));
  if (!(allowEmptyExtras && img.stdErr.empty()) && img.stdErr.size() != 3 * n)
    throw Error(ctx + ": stdErr holds " + std::to_string(img.stdErr.size()) +
                " floats, expected " + std::to_string(3 * n));
  if (!(allowEmptyExtras && img.samples.empty()) && img.samples.size() != n)
    throw Error(ctx + ": samples holds " + std::to_string(img.samples.size()) +
                " floats, expected " + std::to_string(n));
}

/// The exact sRGB OETF for a linear value in [0, 1].
double srgbEncode(double v) {
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

std::uint8_t toByte(double linear) {
  if (!(linear > 0)) return 0;  // also catches NaN
  if (linear >= 1) return 255;
  const double s = srgbEncode(linear) * 255.0;
  return static_cast<std::uint8_t>(std::min(255.0, std::floor(s + 0.5)));
}

/// Largest ratio of the pixel data an EXR header declares (counted as three HALF channels,
/// the least that holds R, G and B) to the file's size. Deflate, the strongest of the
/// compressions RadGather writes, stays below ~1032:1; a tiny file declaring a huge image is
/// corrupt, and reading it would allocate for the declared size before failing.
constexpr std::int64_t kMaxExrRatio = 2048;

/// Checks the headers of an EXR file before OpenEXR reads them, as OpenEXR 3.1 allocates what
/// a header declares (an attribute of any size, a preview's pixels, the chunk tables and line
/// buffers of the data window) before it can find the file too short, and reads a typed
/// attribute by its type whatever size it declares. So each attribute must be as OpenEXR will
/// read it: a known fixed-size type with its exact size, a channel list whose entries fill its
/// declared size, a string vector or preview whose contents fill it, any other attribute within
/// the file; and the data window of the first part must be non-empty, at most kMaxPixels and
/// plausible for the file's size (kMaxExrRatio). Throws rg::Error (input) saying which.
void precheckExr(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return;  // OpenEXR reports it
  std::vector<unsigned char> head;
  unsigned char buf[1 << 16];
  size_t n;
  // The headers come first; 16 MiB of attributes is far beyond any real file's.
  while (head.size() < (16u << 20) && (n = std::fread(buf, 1, sizeof buf, f)) > 0) head.insert(head.end(), buf, buf + n);
  std::fseek(f, 0, SEEK_END);
  const long size = std::ftell(f);
  std::fclose(f);
  auto bad = [&](const std::string& why) { throw Error("readExr " + quoted(path) + ": corrupt file: " + why); };
  auto i32 = [&](size_t at) {
    std::uint32_t v = 0;
    for (int k = 3; k >= 0; --k) v = (v << 8) | head[at + size_t(k)];
    return std::int32_t(v);
  };
  if (head.size() < 8 || i32(0) != 20000630) return;  // not EXR: OpenEXR reports it
  const bool multipart = (i32(4) & 0x1000) != 0;
  size_t pos = 8;
  auto cstring = [&](size_t& at, size_t end, const char* what) {
    const size_t start = at;
    while (at < end && head[at] != 0) ++at;
    if (at >= end) bad(std::string("header ends inside ") + what);
    return std::string(reinterpret_cast<const char*>(head.data() + start), at++ - start);
  };
  static const std::pair<const char*, int> kFixed[] = {
      {"box2i", 16}, {"box2f", 16}, {"int", 4}, {"float", 4}, {"double", 8}, {"v2i", 8}, {"v2f", 8},
      {"v2d", 16}, {"v3i", 12}, {"v3f", 12}, {"v3d", 24}, {"compression", 1}, {"lineOrder", 1},
      {"envmap", 1}, {"deepImageState", 1}, {"chromaticities", 32}, {"tiledesc", 9}, {"m33f", 36},
      {"m44f", 64}, {"m33d", 72}, {"m44d", 128}, {"keycode", 28}, {"timecode", 8}, {"rational", 8}};
  bool first = true, window = false;
  std::int64_t w = 0, h = 0;
  while (true) {  // the headers: one, or for a multi-part file, each up to an empty one
    if (pos >= head.size()) bad("header not terminated");
    if (head[pos] == 0) {
      if (first) bad("empty header");
      break;  // an empty header: the end of a multi-part file's headers
    }
    while (true) {  // the attributes of one header, up to its terminating 0
      if (pos >= head.size()) bad("header not terminated");
      if (head[pos] == 0) {
        ++pos;
        break;
      }
      const std::string name = cstring(pos, head.size(), "an attribute name");
      const std::string type = cstring(pos, head.size(), "an attribute type");
      if (pos + 4 > head.size()) bad("header ends inside attribute '" + name + "'");
      const std::int64_t bytes = i32(pos);
      pos += 4;
      const std::string what = "attribute '" + name + "' (" + type + ", " + std::to_string(bytes) + " bytes)";
      if (bytes < 0 || bytes > std::int64_t(head.size() - pos)) bad(what + " is longer than the rest of the file");
      const size_t end = pos + size_t(bytes);
      for (const auto& [t, len] : kFixed)
        if (type == t && bytes != len) bad(what + ": a " + type + " has " + std::to_string(len) + " bytes");
      size_t at = pos;
      if (type == "chlist") {  // entries: name, type, pLinear + 3 reserved, x and y sampling; then 0
        while (at < end && head[at] != 0) {
          cstring(at, end, "a channel name");
          at += 16;
        }
        if (at + 1 != end) bad(what + ": its channels do not fill it");
      } else if (type == "stringvector") {  // entries: length, characters
        while (at < end) {
          if (end - at < 4 || i32(at) < 0 || std::int64_t(i32(at)) > std::int64_t(end - at - 4))
            bad(what + ": its strings do not fill it");
          at += 4 + size_t(i32(at));
        }
      } else if (type == "preview") {  // width, height, then 4 bytes per pixel
        if (bytes < 8) bad(what + ": its pixels do not fill it");
        const std::uint64_t pw = std::uint32_t(i32(pos)), ph = std::uint32_t(i32(pos + 4));
        if ((pw != 0 && ph > std::uint64_t(bytes - 8) / 4 / pw) || 4 * pw * ph != std::uint64_t(bytes - 8))
          bad(what + ": its pixels do not fill it");
      }
      if (first && name == "dataWindow" && type == "box2i") {
        w = std::int64_t(i32(pos + 8)) - i32(pos) + 1;
        h = std::int64_t(i32(pos + 12)) - i32(pos + 4) + 1;
        window = true;
      }
      pos = end;
    }
    if (!multipart) break;
    first = false;
  }
  if (!window) return;  // OpenEXR reports the missing attribute
  if (w <= 0 || h <= 0) throw Error("readExr " + quoted(path) + ": empty data window");
  if (w > kMaxPixels || h > kMaxPixels || w * h > kMaxPixels)
    throw Error("readExr " + quoted(path) + ": image too large (" + std::to_string(w) + "x" + std::to_string(h) + ")");
  if (6 * w * h > kMaxExrRatio * std::int64_t(size))
    bad("its header declares " + std::to_string(w) + "x" + std::to_string(h) + " pixels, too many for a file of " +
        std::to_string(size) + " bytes");
}

} // namespace

Image::Image(int w, int h) {
  if (w < 0 || h < 0)
    throw Error("Image: negative size " + std::to_string(w) + "x" + std::to_string(h));
  width = w;
  height = h;
  const std::size_t n = pixelCount();
  rgb.assign(3 * n, 0.0f);
  stdErr.assign(3 * n, 0.0f);
  samples.assign(n, 0.0f);
}

// ---------------------------------------------------------------------------------------------
// OpenEXR

void writeExr(const std::string& path, const Image& img) {
  checkConsistent(img, "writeExr", path, true);
  if (img.width == 0 || img.height == 0)
    throw Error("writeExr " + quoted(path) + ": cannot write an empty image (" +
                std::to_string(img.width) + "x" + std::to_string(img.height) + ")");

  const std::size_t n = img.pixelCount();
  std::vector<float> zeros;
  if (img.stdErr.empty() || img.samples.empty()) zeros.assign(3 * n, 0.0f);
  const float* stdErr = img.stdErr.empty() ? zeros.data() : img.stdErr.data();
  const float* samples = img.samples.empty() ? zeros.data() : img.samples.data();

  bool opened = false;
  try {
    Imf::Header header(img.width, img.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    header.insert("software", Imf::StringAttribute("RadGather"));
    for (int c = 0; c < 3; ++c) {
      header.channels().insert(kRgbNames[c], Imf::Channel(Imf::FLOAT));
      header.channels().insert(kStdErrNames[c], Imf::Channel(Imf::FLOAT));
    }
    header.channels().insert(kSamplesName, Imf::Channel(Imf::FLOAT));

    const std::size_t px3 = 3 * sizeof(float);
    const std::size_t row3 = px3 * std::size_t(img.width);
    Imf::FrameBuffer fb;
    for (int c = 0; c < 3; ++c) {
      fb.insert(kRgbNames[c],
                Imf::Slice(Imf::FLOAT, (char*)(img.rgb.data() + c), px3, row3));
      fb.insert(kStdErrNames[c], Imf::Slice(Imf::FLOAT, (char*)(stdErr + c), px3, row3));
    }
    fb.insert(kSamplesName, Imf::Slice(Imf::FLOAT, (char*)samples, sizeof(float),
                                       sizeof(float) * std::size_t(img.width)));

    Imf::OutputFile file(path.c_str(), header);
    opened = true;
    file.setFrameBuffer(fb);
    file.writePixels(img.height);
  } catch (const std::exception& e) {
    // Only remove a file this call created (not one that could not be opened).
    if (opened) std::remove(path.c_str());
    throw Error("writeExr: cannot write " + quoted(path) + ": " + e.what(), ErrorKind::IO);
  }
}

Image readExr(const std::string& path) {
  precheckExr(path);
  try {
    Imf::InputFile file(path.c_str());
    const Imf::Header& header = file.header();
    const Imath::Box2i dw = header.dataWindow();
    const std::int64_t w = std::int64_t(dw.max.x) - dw.min.x + 1;
    const std::int64_t h = std::int64_t(dw.max.y) - dw.min.y + 1;
    if (w <= 0 || h <= 0)
      throw Error("readExr " + quoted(path) + ": empty data window");
    if (w > kMaxPixels || h > kMaxPixels || w * h > kMaxPixels)
      throw Error("readExr " + quoted(path) + ": image too large (" + std::to_string(w) + "x" +
                  std::to_string(h) + ")");

    const Imf::ChannelList& channels = header.channels();
    auto usable = [&](const char* name, bool required) {
      const Imf::Channel* ch = channels.findChannel(name);
      if (!ch) {
        if (required)
          throw Error("readExr " + quoted(path) + ": no channel \"" + name +
                      "\" (R, G and B are required)");
        return false;
      }
      if (ch->xSampling != 1 || ch->ySampling != 1)
        throw Error("readExr " + quoted(path) + ": channel \"" + name +
                    "\" is subsampled, which is not supported");
      return true;
    };

    Image img(static_cast<int>(w), static_cast<int>(h));
    const std::size_t px3 = 3 * sizeof(float);
    const std::size_t row3 = px3 * std::size_t(w);
    Imf::FrameBuffer fb;
    for (int c = 0; c < 3; ++c) {
      if (usable(kRgbNames[c], true))
        fb.insert(kRgbNames[c], Imf::Slice::Make(Imf::FLOAT, img.rgb.data() + c, dw, px3, row3));
      if (usable(kStdErrNames[c], false))
        fb.insert(kStdErrNames[c],
                  Imf::Slice::Make(Imf::FLOAT, img.stdErr.data() + c, dw, px3, row3));
    }
    if (usable(kSamplesName, false))
      fb.insert(kSamplesName, Imf::Slice::Make(Imf::FLOAT, img.samples.data(), dw, sizeof(float),
                                               sizeof(float) * std::size_t(w)));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    return img;
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw Error("readExr: out of memory reading " + quoted(path), ErrorKind::IO);
  } catch (const std::exception& e) {
    throw Error("readExr: cannot read " + quoted(path) + ": " + e.what(), ErrorKind::IO);
  }
}

// ---------------------------------------------------------------------------------------------
// PNG preview

void writePng(const std::string& path, const Image& img, double exposure) {
  checkConsistent(img, "writePng", path, true);
  if (img.width == 0 || img.height == 0)
    throw Error("writePng " + quoted(path) + ": cannot write an empty image (" +
                std::to_string(img.width) + "x" + std::to_string(img.height) + ")");
  if (!std::isfinite(exposure))
    throw Error("writePng " + quoted(path) + ": exposure must be finite");
  if (std::int64_t(img.width) * 3 > std::numeric_limits<png_int_32>::max() ||
      img.height > 0x7fffffff)
    throw Error("writePng " + quoted(path) + ": image too wide for PNG");

  const double scale = std::exp2(exposure);
  const std::size_t n = img.pixelCount();
  std::vector<std::uint8_t> bytes(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const float* p = img.rgb.data() + 3 * i;
    const bool finite = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
    for (int c = 0; c < 3; ++c) bytes[3 * i + c] = finite ? toByte(double(p[c]) * scale) : 0;
  }

  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = png_uint_32(img.width);
  image.height = png_uint_32(img.height);
  image.format = PNG_FORMAT_RGB;
  const int ok = png_image_write_to_file(&image, path.c_str(), 0, bytes.data(),
                                         png_int_32(3 * img.width), nullptr);
  const std::string message = image.message;
  png_image_free(&image);
  if (!ok) throw Error("writePng: cannot write " + quoted(path) + ": " + message, ErrorKind::IO);
}

// ---------------------------------------------------------------------------------------------
// Exposure and comparison

double autoExposure(const Image& img) {
  checkConsistent(img, "autoExposure", "", true);
  const std::size_t n = img.pixelCount();
  std::vector<double> lum;
  lum.reserve(n);
  double maxLum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const float* p = img.rgb.data() + 3 * i;
    const double y = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    if (!std::isfinite(y)) continue;
    const double v = std::max(0.0, y);
    maxLum = std::max(maxLum, v);
    lum.push_back(v);
  }
  if (lum.empty() || maxLum <= 0) return 0;
  // Nearest rank: the smallest value with at least 99% of the values <= it.
  // (the tiny offset keeps 0.99 * 100 from rounding up to rank 100.)
  std::size_t rank = std::size_t(std::ceil(0.99 * double(lum.size()) - 1e-9));
  rank = std::min(std::max<std::size_t>(rank, 1), lum.size());
  std::nth_element(lum.begin(), lum.begin() + std::ptrdiff_t(rank - 1), lum.end());
  double p = lum[rank - 1];
  if (p <= 0) p = maxLum;
  return -std::log2(p);
}

ImageDiff compare(const Image& a, const Image& b) {
  checkConsistent(a, "compare (first image)", "", true);
  checkConsistent(b, "compare (second image)", "", true);
  if (a.width != b.width || a.height != b.height)
    throw Error("compare: image sizes differ (" + std::to_string(a.width) + "x" +
                std::to_string(a.height) + " vs " + std::to_string(b.width) + "x" +
                std::to_string(b.height) + ")");
  ImageDiff d;
  const std::size_t m = a.rgb.size();
  if (m == 0) return d;
  double sumSq = 0, sumAbs = 0, sumRel = 0;
  bool nan = false;
  for (std::size_t i = 0; i < m; ++i) {
    const double ref = b.rgb[i];
    const double e = std::fabs(double(a.rgb[i]) - ref);
    if (std::isnan(e)) { nan = true; continue; }
    sumSq += e * e;
    sumAbs += e;
    sumRel += e / (std::fabs(ref) + 0.01);
    d.maxAbs = std::max(d.maxAbs, e);
  }
  if (nan) {
    const double q = std::numeric_limits<double>::quiet_NaN();
    return ImageDiff{q, q, q, q};
  }
  d.rmse = std::sqrt(sumSq / double(m));
  d.meanAbs = sumAbs / double(m);
  d.meanRel = sumRel / double(m);
  return d;
}

} // namespace rg
