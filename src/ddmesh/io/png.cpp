#include "ddmesh/io/png.hpp"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace ddmesh {

namespace {

Vec3 unit(Vec3 v) { return v / norm(v); }

}  // namespace

Camera Camera::framing(const std::array<Vec3, 2>& box, int width, int height, const View& view) {
  Camera c;
  c.width = width;
  c.height = height;
  c.center = 0.5 * (box[0] + box[1]);
  // The horizontal axes a, b and the vertical u: (x, y, z), or (x, -z, y) with y up.
  const Vec3 a{1, 0, 0}, b = view.up == 'y' ? Vec3{0, 0, -1} : Vec3{0, 1, 0},
                         u = view.up == 'y' ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
  const double az = view.azimuth * std::numbers::pi / 180,
               el = view.elevation * std::numbers::pi / 180;
  c.forward = view.default_direction ? unit(Vec3{-0.55, 0.8, -0.45})
                                     : -1.0 * (std::cos(el) * std::cos(az) * a +
                                               std::cos(el) * std::sin(az) * b + std::sin(el) * u);
  c.right = unit(cross(c.forward, u));
  c.up = cross(c.right, c.forward);
  // The box's corners, projected, set the extent; then match the picture's aspect ratio.
  double w = 0, h = 0;
  for (int k = 0; k < 8; ++k) {
    const Vec3 p{k & 1 ? box[1].x : box[0].x, k & 2 ? box[1].y : box[0].y,
                 k & 4 ? box[1].z : box[0].z};
    w = std::max(w, std::fabs(dot(p - c.center, c.right)));
    h = std::max(h, std::fabs(dot(p - c.center, c.up)));
  }
  const double aspect = double(width) / height;
  c.half_width = 1.05 * std::max(w, h * aspect);
  c.half_height = c.half_width / aspect;
  return c;
}

std::vector<uint8_t> render(const ColoredTriangleMesh& mesh, const Camera& cam,
                            const std::vector<uint8_t>& outlined) {
  const int W = cam.width, H = cam.height;
  std::vector<uint8_t> rgb(size_t(3) * W * H, 235);
  std::vector<double> depth(size_t(W) * H, std::numeric_limits<double>::infinity());
  // Screen coordinates (x right, y down, in pixels) and depth along forward.
  auto project = [&](Vec3 p, double& x, double& y, double& z) {
    const Vec3 d = p - cam.center;
    x = (dot(d, cam.right) / cam.half_width * 0.5 + 0.5) * W;
    y = (0.5 - dot(d, cam.up) / cam.half_height * 0.5) * H;
    z = dot(d, cam.forward);
  };
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& t = mesh.faces[f];
    double x[3], y[3], z[3];
    for (int i = 0; i < 3; ++i) project(mesh.vertices[t[i]], x[i], y[i], z[i]);
    const double area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
    if (std::fabs(area) < 1e-12) continue;
    const Vec3 n =
        cross(mesh.vertices[t[1]] - mesh.vertices[t[0]], mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    const double light = 0.3 + 0.7 * std::fabs(dot(unit(n), cam.forward));  // a headlight
    // Distance in pixels from the edge opposite vertex i = w_i * |area| / (its length).
    double edge_scale[3] = {0, 0, 0};
    if (!outlined.empty() && outlined[f])
      for (int i = 0; i < 3; ++i) {
        const int a = (i + 1) % 3, b = (i + 2) % 3;
        edge_scale[i] = std::fabs(area) / std::hypot(x[a] - x[b], y[a] - y[b]);
      }
    const int x0 = std::max(0, int(std::floor(std::min({x[0], x[1], x[2]}))));
    const int x1 = std::min(W - 1, int(std::ceil(std::max({x[0], x[1], x[2]}))));
    const int y0 = std::max(0, int(std::floor(std::min({y[0], y[1], y[2]}))));
    const int y1 = std::min(H - 1, int(std::ceil(std::max({y[0], y[1], y[2]}))));
    for (int py = y0; py <= y1; ++py)
      for (int px = x0; px <= x1; ++px) {
        const double sx = px + 0.5, sy = py + 0.5;
        // Barycentric weights from the edge functions.
        const double w0 = ((x[1] - sx) * (y[2] - sy) - (x[2] - sx) * (y[1] - sy)) / area;
        const double w1 = ((x[2] - sx) * (y[0] - sy) - (x[0] - sx) * (y[2] - sy)) / area;
        const double w2 = 1 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const double d = w0 * z[0] + w1 * z[1] + w2 * z[2];
        double& best = depth[size_t(py) * W + px];
        if (d >= best) continue;
        best = d;
        const double edge = std::min({w0 * edge_scale[0], w1 * edge_scale[1], w2 * edge_scale[2]});
        const double shade = edge_scale[0] > 0 && edge < 0.75 ? 0.25 * light : light;
        for (int c = 0; c < 3; ++c) {
          const double v =
              w0 * mesh.colors[t[0]][c] + w1 * mesh.colors[t[1]][c] + w2 * mesh.colors[t[2]][c];
          rgb[(size_t(py) * W + px) * 3 + c] = uint8_t(std::clamp(v * shade, 0.0, 255.0));
        }
      }
  }
  return rgb;
}

std::string encode_png(const std::vector<uint8_t>& rgb, int width, int height) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw std::runtime_error("libpng: out of memory");
  }
  std::string out;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("libpng: cannot encode the picture");
  }
  png_set_write_fn(
      png, &out,
      [](png_structp p, png_bytep data, png_size_t n) {
        static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<char*>(data), n);
      },
      nullptr);
  png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y)
    png_write_row(png, const_cast<png_bytep>(rgb.data() + size_t(y) * width * 3));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

std::vector<uint8_t> read_png(const std::string& path, int& width, int& height) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str()))
    throw std::runtime_error(path + ": not a readable PNG: " + image.message);
  image.format = PNG_FORMAT_RGB;
  std::vector<uint8_t> rgb(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr)) {
    png_image_free(&image);
    throw std::runtime_error(path + ": cannot decode: " + image.message);
  }
  width = int(image.width);
  height = int(image.height);
  return rgb;
}

void draw_number(std::vector<uint8_t>& rgb, int width, int height, int x, int y, long number,
                 int scale) {
  // The digits 0-9, five rows of three pixels each, a row's bits from left (4) to right (1).
  static constexpr uint8_t kFont[10][5] = {
      {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
      {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7}};
  const std::string digits = std::to_string(number < 0 ? -number : number);
  const int box_w = int(digits.size()) * 4 + 1, box_h = 7;  // in font pixels
  auto fill = [&](int px, int py, uint8_t value) {
    for (int dy = 0; dy < scale; ++dy)
      for (int dx = 0; dx < scale; ++dx) {
        const int X = x + px * scale + dx, Y = y + py * scale + dy;
        if (X < 0 || Y < 0 || X >= width || Y >= height) continue;
        for (int c = 0; c < 3; ++c) rgb[(size_t(Y) * width + X) * 3 + c] = value;
      }
  };
  for (int py = 0; py < box_h; ++py)
    for (int px = 0; px < box_w; ++px) fill(px, py, 255);
  for (size_t k = 0; k < digits.size(); ++k)
    for (int row = 0; row < 5; ++row)
      for (int col = 0; col < 3; ++col)
        if (kFont[digits[k] - '0'][row] & (4 >> col)) fill(1 + int(k) * 4 + col, 1 + row, 20);
}

std::vector<uint8_t> contact_sheet(const std::vector<std::vector<uint8_t>>& pictures,
                                   const std::vector<long>& numbers, int width, int height,
                                   int columns, int shrink, int& sheet_width, int& sheet_height) {
  const int w = width / shrink, h = height / shrink;
  const int rows = (int(pictures.size()) + columns - 1) / columns;
  sheet_width = w * columns;
  sheet_height = h * std::max(rows, 1);
  std::vector<uint8_t> sheet(size_t(3) * sheet_width * sheet_height, 235);
  for (size_t k = 0; k < pictures.size(); ++k) {
    const int ox = int(k % columns) * w, oy = int(k / columns) * h;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 3; ++c) {  // the mean of each shrink by shrink block
          int sum = 0;
          for (int dy = 0; dy < shrink; ++dy)
            for (int dx = 0; dx < shrink; ++dx)
              sum += pictures[k][(size_t(y * shrink + dy) * width + x * shrink + dx) * 3 + c];
          sheet[(size_t(oy + y) * sheet_width + ox + x) * 3 + c] = uint8_t(sum / (shrink * shrink));
        }
  }
  // Each number in its tile's corner (a tile is far wider than any frame number).
  for (size_t k = 0; k < pictures.size() && k < numbers.size(); ++k)
    draw_number(sheet, sheet_width, sheet_height, int(k % columns) * w + 4,
                int(k / columns) * h + 4, numbers[k], 3);
  return sheet;
}

}  // namespace ddmesh
