// ddmesh: pictures of a frame's surfaces, rendered in software and written as PNG.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ddmesh/io/ply.hpp"

namespace ddmesh {

// Where a camera looks from: the eye's direction at `azimuth` degrees around the `up` axis
// (from the first horizontal axis: x, toward y for "z" up, toward -z for "y" up) and
// `elevation` degrees above the horizontal plane; `default_direction` for ddmesh's own, from
// above, in front and to the side, z up.
struct View {
  bool default_direction = true;
  double azimuth = 0, elevation = 0;
  char up = 'z';  // 'z' or 'y'
};

// A fixed orthographic camera looking at a box from one direction, the box filling the
// picture: the same for every frame of a run, so that frames line up.
struct Camera {
  Vec3 center, right, up, forward;  // forward points from the eye into the scene
  double half_width = 1, half_height = 1;
  int width = 960, height = 720;

  // Looks at the box [lo, hi] from `view`'s direction.
  static Camera framing(const std::array<Vec3, 2>& box, int width, int height,
                        const View& view = {});
};

// The mesh's triangles rasterized with a depth buffer: per-vertex colors, lit by a light at
// the eye (both sides of a face lit alike), on a light gray background. Faces f with
// outlined[f] != 0 (when outlined is not empty) get their edges drawn dark, a pixel wide, so
// that a cut through tetrahedra shows them. Returns width by height RGB bytes, row by row from
// the top.
std::vector<uint8_t> render(const ColoredTriangleMesh& mesh, const Camera& camera,
                            const std::vector<uint8_t>& outlined = {});

// The RGB picture as PNG bytes (libpng).
std::string encode_png(const std::vector<uint8_t>& rgb, int width, int height);

// Decodes a PNG file into 8-bit RGB (alpha dropped, palettes and gray expanded).
// Throws std::runtime_error naming the file when it is not a readable PNG.
std::vector<uint8_t> read_png(const std::string& path, int& width, int& height);

// Writes the decimal `number` into the RGB picture with its top left corner at (x, y): dark
// digits of a 3 by 5 pixel font, each pixel a `scale` by `scale` square, on a white box one
// pixel (scaled) wider on every side. What falls outside the picture is left out.
void draw_number(std::vector<uint8_t>& rgb, int width, int height, int x, int y, long number,
                 int scale);

// A contact sheet: the pictures (all width by height) shrunk by `shrink` and tiled row by
// row, `columns` a row, on the background gray, each with its number from `numbers` (the
// frame, one a picture) in its top left corner. Returns its RGB bytes and size.
std::vector<uint8_t> contact_sheet(const std::vector<std::vector<uint8_t>>& pictures,
                                   const std::vector<long>& numbers, int width, int height,
                                   int columns, int shrink, int& sheet_width, int& sheet_height);

}  // namespace ddmesh
