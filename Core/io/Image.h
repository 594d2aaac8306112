#pragma once
// Per-pixel float images of the final gather: linear radiance, the standard error of each
// channel's estimate and the sample count, with OpenEXR I/O, an 8-bit sRGB PNG preview,
// automatic exposure and an error summary between two images.
// Every failure (bad file, bad size, inconsistent image) throws rg::Error naming the file.
#include <cstddef>
#include <string>
#include <vector>

namespace rg {

struct Image {
  int width = 0, height = 0;
  std::vector<float> rgb;      ///< 3 per pixel, linear radiance, row-major, row 0 = TOP of the image
  std::vector<float> stdErr;   ///< 3 per pixel: standard error of each channel's estimate
  std::vector<float> samples;  ///< 1 per pixel: number of samples

  Image() = default;
  /// Allocates all three arrays, zero-filled. Throws rg::Error if w or h is negative.
  Image(int w, int h);

  std::size_t pixelCount() const { return std::size_t(width) * std::size_t(height); }
  /// Pixel index of column x, row y (row 0 = top). No bounds check.
  std::size_t index(int x, int y) const { return std::size_t(y) * std::size_t(width) + std::size_t(x); }

  /// Pointers to the 3 radiance / standard-error floats of pixel (x, y). No bounds check.
  float* rgbAt(int x, int y) { return rgb.data() + 3 * index(x, y); }
  const float* rgbAt(int x, int y) const { return rgb.data() + 3 * index(x, y); }
  float* stdErrAt(int x, int y) { return stdErr.data() + 3 * index(x, y); }
  const float* stdErrAt(int x, int y) const { return stdErr.data() + 3 * index(x, y); }
  float& samplesAt(int x, int y) { return samples[index(x, y)]; }
  float samplesAt(int x, int y) const { return samples[index(x, y)]; }

  void setRgb(int x, int y, float r, float g, float b) {
    float* p = rgbAt(x, y);
    p[0] = r; p[1] = g; p[2] = b;
  }
};

/// Writes an OpenEXR scanline file, ZIP compressed, 32-bit FLOAT channels
/// "R","G","B", "StdError.R","StdError.G","StdError.B", "Samples", and a string attribute
/// "software" = "RadGather". rgb must hold 3*width*height floats; stdErr and samples must
/// either have their full size or be empty (then zeros are written). Size 0 -> rg::Error.
void writeExr(const std::string& path, const Image& img);

/// Reads an OpenEXR file (any data window origin; row 0 = top = lowest y). R, G, B are
/// required; StdError.R/G/B and Samples are optional (0 when absent). HALF/UINT channels are
/// converted to float. Missing R/G/B, subsampled channels, an unreadable/corrupt file, zero
/// or absurd size (more than 2^28 pixels, or more than the file could hold: a header attribute
/// longer than the file, or 2048 times the file's size in pixel data as three HALF channels)
/// -> rg::Error, before anything is allocated for the declared size.
Image readExr(const std::string& path);

/// Writes an 8-bit RGB sRGB PNG preview of img.rgb: each channel is scaled by 2^exposure,
/// clamped to [0, 1], encoded with the exact sRGB OETF and rounded to nearest.
/// A pixel with a NaN/Inf channel becomes black; negative channel values become 0.
void writePng(const std::string& path, const Image& img, double exposure = 0 /* stops */);

/// Exposure in stops such that the 99th percentile (nearest rank) of the Rec.709 luminance
/// 0.2126 R + 0.7152 G + 0.0722 B maps to 1.0. Non-finite pixels are ignored, negative
/// luminance counts as 0. If the percentile is 0 the brightest pixel is used instead;
/// returns 0 if the image is black (or empty).
double autoExposure(const Image& img);

struct ImageDiff {
  double rmse = 0;     ///< sqrt(mean((a-b)^2))
  double meanAbs = 0;  ///< mean |a-b|
  double maxAbs = 0;   ///< max |a-b|
  double meanRel = 0;  ///< mean |a-b| / (|b| + 0.01)  (b is the reference)
};

/// Error of a against the reference b over all rgb channel values of all pixels.
/// Sizes must match (rg::Error otherwise). If any difference is NaN all fields are NaN.
ImageDiff compare(const Image& a, const Image& b);

} // namespace rg
