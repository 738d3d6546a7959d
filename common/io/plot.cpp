#include "io/plot.hpp"

#include <png.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "core/files.hpp"

namespace plan3d {
namespace {

// 5x7 glyphs, one string of 35 cells per character ('#' = ink), row by row. Lower case is drawn
// with the upper-case glyphs.
const std::map<char, const char*>& glyphs() {
  static const std::map<char, const char*> g = {
      {'A', ".###.#...##...########...##...##...#"}, {'B', "####.#...##...#####.#...##...#####."},
      {'C', ".###.#...##....#....#....#...#.###."}, {'D', "####.#...##...##...##...##...#####."},
      {'E', "######....#....####.#....#....#####"}, {'F', "######....#....####.#....#....#...."},
      {'G', ".###.#...##....#.####...##...#.####"}, {'H', "#...##...##...#######...##...##...#"},
      {'I', ".###...#....#....#....#....#...###."}, {'J', "..###...#....#....#.#..#.#..#..##.."},
      {'K', "#...##..#.#.#..##...#.#..#..#.#...#"}, {'L', "#....#....#....#....#....#....#####"},
      {'M', "#...###.###.#.##...##...##...##...#"}, {'N', "#...###..##.#.##..###...##...##...#"},
      {'O', ".###.#...##...##...##...##...#.###."}, {'P', "####.#...##...#####.#....#....#...."},
      {'Q', ".###.#...##...##...##.#.##..#..##.#"}, {'R', "####.#...##...#####.#.#..#..#.#...#"},
      {'S', ".####....#.....###.....#....#####.."}, {'T', "#####..#....#....#....#....#....#.."},
      {'U', "#...##...##...##...##...##...#.###."}, {'V', "#...##...##...##...##...#.#.#...#.."},
      {'W', "#...##...##...##.#.##.#.###.###...#"}, {'X', "#...##...#.#.#...#...#.#.#...##...#"},
      {'Y', "#...##...#.#.#...#....#....#....#.."}, {'Z', "#####....#...#...#...#...#....#####"},
      {'0', ".###.#...##..###.#.###..##...#.###."}, {'1', "..#...##....#....#....#....#...###."},
      {'2', ".###.#...#....#...#...#...#...#####"}, {'3', "#####...#...#.....#....##...#.###."},
      {'4', "...#...##..#.#.#..#.#####...#....#."}, {'5', "#####....####.....#....##...#.###."},
      {'6', "..##..#...#....####.#...##...#.###."}, {'7', "#####....#...#...#...#....#....#..."},
      {'8', ".###.#...##...#.###.#...##...#.###."}, {'9', ".###.#...##...#.####....#...#..##.."},
      {'.', "..............................##..."}, {',', ".........................##...#..#.."},
      {'-', "...............###................."}, {'+', ".......#....#..#####..#....#......."},
      {':', ".....##...##.........##...##......."}, {'(', "...#...#...#....#....#.....#.....#."},
      {')', ".#.....#.....#....#....#...#...#..."}, {'%', "##...##..#...#...#...#...#..##...##"},
      {'/', ".....#...#...#...#...#...#........."}, {'_', "..............................#####"},
      {'=', "..........#####.....#####.........."}, {'<', "...#...#...#...#.....#.....#.....#."},
      {'>', ".#.....#.....#.....#...#...#...#..."}, {'\'', "..#....#...#......................."},
      {'!', "..#....#....#....#....#.........#.."}, {'?', ".###.#...#....#...#...#.........#.."},
      {'[', ".###..#....#....#....#....#....###."}, {']', ".###....#....#....#....#....#..###."},
      {'#', ".#.#..#.#.#####.#.#.#####.#.#..#.#."}, {'*', ".......#..#.#.#.###.#.#.#..#......."},
      {'"', ".#.#..#.#..#.#....................."}
  };
  return g;
}

}  // namespace

Canvas::Canvas(int w, int h, Rgb bg) : w_(w), h_(h), rgb_(static_cast<size_t>(w) * h * 3) {
  for (size_t i = 0; i < rgb_.size(); i += 3) std::copy(bg.begin(), bg.end(), rgb_.begin() + static_cast<long>(i));
}

void Canvas::pixel(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
  const size_t i = (static_cast<size_t>(y) * w_ + x) * 3;
  rgb_[i] = c[0];
  rgb_[i + 1] = c[1];
  rgb_[i + 2] = c[2];
}

void Canvas::line(double x0, double y0, double x1, double y1, Rgb c, int thickness) {
  const double len = std::hypot(x1 - x0, y1 - y0);
  const int steps = std::max(1, static_cast<int>(std::ceil(len * 2)));
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    const int x = static_cast<int>(std::lround(x0 + t * (x1 - x0))), y = static_cast<int>(std::lround(y0 + t * (y1 - y0)));
    for (int dy = -(thickness - 1) / 2; dy <= thickness / 2; ++dy)
      for (int dx = -(thickness - 1) / 2; dx <= thickness / 2; ++dx) pixel(x + dx, y + dy, c);
  }
}

void Canvas::rect(int x0, int y0, int x1, int y1, Rgb c, bool filled) {
  if (filled) {
    for (int y = std::min(y0, y1); y <= std::max(y0, y1); ++y)
      for (int x = std::min(x0, x1); x <= std::max(x0, x1); ++x) pixel(x, y, c);
    return;
  }
  line(x0, y0, x1, y0, c);
  line(x1, y0, x1, y1, c);
  line(x1, y1, x0, y1, c);
  line(x0, y1, x0, y0, c);
}

void Canvas::disc(double cx, double cy, double r, Rgb c) {
  for (int y = static_cast<int>(cy - r); y <= static_cast<int>(cy + r) + 1; ++y)
    for (int x = static_cast<int>(cx - r); x <= static_cast<int>(cx + r) + 1; ++x)
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) pixel(x, y, c);
}

void Canvas::text(int x, int y, const std::string& s, Rgb c, int scale) {
  for (size_t k = 0; k < s.size(); ++k) {
    const char ch = static_cast<char>(std::toupper(static_cast<unsigned char>(s[k])));
    auto it = glyphs().find(ch);
    if (it == glyphs().end()) continue;  // space and unknown characters: blank
    for (int row = 0; row < 7; ++row)
      for (int col = 0; col < 5; ++col)
        if (it->second[row * 5 + col] == '#')
          for (int sy = 0; sy < scale; ++sy)
            for (int sx = 0; sx < scale; ++sx)
              pixel(x + static_cast<int>(k) * 6 * scale + col * scale + sx, y + row * scale + sy, c);
  }
}

void Canvas::save(const std::string& path) const {
  std::string data;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) throw InputError("png", path, "cannot initialise libpng");
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw InputError("png", path, "libpng failed to encode the image");
  }
  png_set_write_fn(
      png, &data,
      [](png_structp p, png_bytep bytes, png_size_t n) {
        static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<const char*>(bytes), n);
      },
      nullptr);
  png_set_IHDR(png, info, static_cast<png_uint_32>(w_), static_cast<png_uint_32>(h_), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < h_; ++y) png_write_row(png, const_cast<png_bytep>(&rgb_[static_cast<size_t>(y) * w_ * 3]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  writeFileAtomic(path, [&](std::ostream& out) { out.write(data.data(), static_cast<std::streamsize>(data.size())); },
                  "png");
}

Rgb seriesColor(size_t i) {
  static const Rgb palette[] = {{214, 39, 40},  {31, 119, 180}, {44, 160, 44},  {255, 127, 14}, {148, 103, 189},
                                {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34}, {23, 190, 207}};
  return palette[i % (sizeof(palette) / sizeof(palette[0]))];
}

namespace {
std::string tickLabel(double v) {
  char buf[32];
  if (std::abs(v) >= 1000 || (std::abs(v - std::round(v)) < 1e-9)) {
    std::snprintf(buf, sizeof(buf), "%.0f", v);
  } else {
    std::snprintf(buf, sizeof(buf), "%.4g", v);
  }
  return buf;
}
double niceStep(double range, int ticks) {
  const double raw = range / ticks, mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) return m * mag;
  return 10 * mag;
}
}  // namespace

void lineChart(const std::string& path, const std::string& title, const std::string& x_label,
               const std::string& y_label, const std::vector<Series>& series, int w, int h) {
  Canvas c(w, h);
  const int left = 80, right = 220, top = 40, bottom = 60;
  double x0 = INFINITY, x1 = -INFINITY, y0 = 0, y1 = -INFINITY;
  for (const Series& s : series) {
    for (double v : s.x) x0 = std::min(x0, v), x1 = std::max(x1, v);
    for (double v : s.y) y1 = std::max(y1, v);
  }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1;
  if (x1 <= x0) x1 = x0 + 1;
  if (!(y1 > y0)) y1 = y0 + 1;
  y1 *= 1.05;
  const double pw = w - left - right, ph = h - top - bottom;
  auto X = [&](double v) { return left + (v - x0) / (x1 - x0) * pw; };
  auto Y = [&](double v) { return top + ph - (v - y0) / (y1 - y0) * ph; };
  const Rgb axis{60, 60, 60}, grid{225, 225, 225};
  const double xs = niceStep(x1 - x0, 6), ys = niceStep(y1 - y0, 6);
  for (double v = std::ceil(x0 / xs) * xs; v <= x1 + 1e-9; v += xs) {
    c.line(X(v), top, X(v), top + ph, grid);
    const std::string l = tickLabel(v);
    c.text(static_cast<int>(X(v)) - Canvas::textWidth(l) / 2, static_cast<int>(top + ph) + 8, l, axis);
  }
  for (double v = std::ceil(y0 / ys) * ys; v <= y1 + 1e-9; v += ys) {
    c.line(left, Y(v), left + pw, Y(v), grid);
    const std::string l = tickLabel(v);
    c.text(left - 8 - Canvas::textWidth(l), static_cast<int>(Y(v)) - 3, l, axis);
  }
  c.rect(left, top, static_cast<int>(left + pw), static_cast<int>(top + ph), axis, false);
  c.text(left, 12, title, {0, 0, 0}, 2);
  c.text(static_cast<int>(left + pw / 2) - Canvas::textWidth(x_label) / 2, h - 24, x_label, axis);
  c.text(8, top - 16, y_label, axis);
  for (size_t i = 0; i < series.size(); ++i) {
    const Series& s = series[i];
    const Rgb col = seriesColor(i);
    for (size_t k = 0; k + 1 < s.x.size(); ++k) c.line(X(s.x[k]), Y(s.y[k]), X(s.x[k + 1]), Y(s.y[k + 1]), col, 2);
    for (size_t k = 0; k < s.x.size(); ++k) c.disc(X(s.x[k]), Y(s.y[k]), 3.5, col);
    const int ly = top + 10 + static_cast<int>(i) * 18;
    c.line(left + pw + 16, ly + 3, left + pw + 40, ly + 3, col, 3);
    c.text(static_cast<int>(left + pw) + 46, ly, s.name, {0, 0, 0});
  }
  c.save(path);
}

void topDownView(const std::string& path, const TopDownInput& in, int size) {
  Box3 b = in.roi;
  for (const Vec2& p : in.path) {
    b.min_m.head<2>() = b.min_m.head<2>().cwiseMin(p);
    b.max_m.head<2>() = b.max_m.head<2>().cwiseMax(p);
  }
  b = b.expanded(3.0);
  const double span = std::max(b.size().x(), b.size().y());
  const int margin = 30;
  const double scale = (size - 2 * margin) / span;
  auto X = [&](double x) { return margin + (x - b.min_m.x()) * scale; };
  auto Y = [&](double y) { return size - margin - (y - b.min_m.y()) * scale; };
  Canvas c(size, size + 20);
  // Scene: fill each triangle by sampling (grey where the footprint is covered).
  for (const auto& t : in.triangles) {
    const double minx = std::min({t[0].x(), t[1].x(), t[2].x()}), maxx = std::max({t[0].x(), t[1].x(), t[2].x()});
    const double miny = std::min({t[0].y(), t[1].y(), t[2].y()}), maxy = std::max({t[0].y(), t[1].y(), t[2].y()});
    if (maxx < b.min_m.x() || minx > b.max_m.x() || maxy < b.min_m.y() || miny > b.max_m.y()) continue;
    const double area = (t[1] - t[0]).x() * (t[2] - t[0]).y() - (t[1] - t[0]).y() * (t[2] - t[0]).x();
    if (std::abs(area) < 1e-9) continue;
    for (int py = static_cast<int>(Y(maxy)); py <= static_cast<int>(Y(miny)) + 1; ++py)
      for (int px = static_cast<int>(X(minx)); px <= static_cast<int>(X(maxx)) + 1; ++px) {
        const Vec2 q(b.min_m.x() + (px - margin) / scale, b.min_m.y() + (size - margin - py) / scale);
        double w[3];
        for (int k = 0; k < 3; ++k) {
          const Vec2& a = t[k];
          const Vec2& bb = t[(k + 1) % 3];
          w[k] = ((bb - a).x() * (q - a).y() - (bb - a).y() * (q - a).x()) / area;
        }
        if (w[0] >= 0 && w[1] >= 0 && w[2] >= 0) c.pixel(px, py, {190, 190, 190});
      }
  }
  c.rect(static_cast<int>(X(in.roi.min_m.x())), static_cast<int>(Y(in.roi.min_m.y())),
         static_cast<int>(X(in.roi.max_m.x())), static_cast<int>(Y(in.roi.max_m.y())), {44, 160, 44}, false);
  for (size_t i = 0; i + 1 < in.path.size(); ++i)
    c.line(X(in.path[i].x()), Y(in.path[i].y()), X(in.path[i + 1].x()), Y(in.path[i + 1].y()), {31, 119, 180}, 1);
  for (const Vec2& p : in.matching) {
    c.disc(X(p.x()), Y(p.y()), 3.5, {255, 127, 14});
    c.disc(X(p.x()), Y(p.y()), 1.8, {255, 255, 255});
  }
  for (const Vec2& p : in.captures) c.disc(X(p.x()), Y(p.y()), 3.0, {214, 39, 40});
  c.text(margin, size, in.title, {0, 0, 0});
  // Scale bar: 10 m.
  c.line(size - margin - 10 * scale, size - 10, size - margin, size - 10, {0, 0, 0}, 2);
  c.text(static_cast<int>(size - margin - 10 * scale), size + 2, "10 M", {0, 0, 0});
  c.save(path);
}

}  // namespace plan3d
