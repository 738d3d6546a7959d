#pragma once
/// Small PNG charts (libpng): line charts for objective-vs-budget and top-down plan views, with
/// a built-in 5x7 pixel font, so that reports need nothing beyond Debian's libpng.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry.hpp"

namespace plan3d {

using Rgb = std::array<uint8_t, 3>;

/// An RGB raster. Drawing clips to the image.
class Canvas {
 public:
  Canvas(int width_px, int height_px, Rgb background = {255, 255, 255});
  int width() const { return w_; }
  int height() const { return h_; }
  void pixel(int x, int y, Rgb c);
  void line(double x0, double y0, double x1, double y1, Rgb c, int thickness = 1);
  void rect(int x0, int y0, int x1, int y1, Rgb c, bool filled);
  void disc(double x, double y, double radius, Rgb c);
  /// Text in the 5x7 font (upper- and lower-case letters, digits, punctuation), scaled.
  void text(int x, int y, const std::string& s, Rgb c, int scale = 1);
  static int textWidth(const std::string& s, int scale = 1) { return static_cast<int>(s.size()) * 6 * scale; }
  /// Writes a PNG through writeFileAtomic; throws InputError on failure.
  void save(const std::string& path) const;

 private:
  int w_, h_;
  std::vector<uint8_t> rgb_;
};

/// A distinct colour per series index.
Rgb seriesColor(size_t i);

struct Series {
  std::string name;
  std::vector<double> x, y;
};

/// A line chart with axes, ticks, a title and a legend.
void lineChart(const std::string& path, const std::string& title, const std::string& x_label,
               const std::string& y_label, const std::vector<Series>& series, int width_px = 900, int height_px = 560);

/// A top-down view: the scene's triangles (grey), the ROI outline, and a path with its capture
/// (filled) and matching (ring) viewpoints.
struct TopDownInput {
  std::vector<std::array<Vec2, 3>> triangles;
  Box3 roi;
  std::vector<Vec2> path;
  std::vector<Vec2> captures;
  std::vector<Vec2> matching;
  std::string title;
};
void topDownView(const std::string& path, const TopDownInput& in, int size_px = 700);

}  // namespace plan3d
