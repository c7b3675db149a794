#pragma once
// Saving and loading occupancy grids in the ROS map_server format: an 8-bit PGM image plus a YAML
// metadata file. Pure C++20 + yaml-cpp; the PGM reader/writer is built in (no OpenCV/Magick).
//
// Reference behaviour: nav2_map_server `map_io.cpp` (ROS 2) for loading, which is the ROS 1
// `map_server` `image_loader.cpp` behaviour for trinary mode; ROS 1 `map_saver` for saving.
//
// ── save_map ────────────────────────────────────────────────────────────────────────────────────
//   * Writes <stem>.pgm (P5, maxval 255, "# CREATOR:" comment) and then <stem>.yaml; `yaml_path`
//     must end in ".yaml" or ".yml". The YAML `image:` is the bare file name (relative to the
//     YAML's directory). Each file is first written to "<file>.tmp" and then renamed into place,
//     so an existing map is never left half-written.
//   * Pixels (map_saver): cell >= occupied_thresh*100 → 0 (black); 0 <= cell <= free_thresh*100 →
//     254; −1 and everything in between → 205. The comparisons allow 1e-9 of slack so that, e.g.,
//     0.65*100 = 65.00000000000001 still classifies 65 as occupied. The first image row is the
//     grid's top row (iy = height−1).
//   * negate = true writes the mirrored pixels 255−v (occupied 255, free 1, unknown 50) and
//     `negate: 1`, so the file loads back to the same grid.
//   * The YAML gets `mode: trinary` and the thresholds from MapFileOptions (map_saver hard-codes
//     0.65/0.196; nav2 writes its parameters, as we do). Numbers are written in the shortest form
//     that reads back to the identical double (always with a '.', so YAML 1.1 readers see floats).
//   * Rejected (MapIoError): width/height not in 1..kMaxMapDimension, data.size() != width*height,
//     a cell outside −1..100 (map_server would silently write it as 205 or 0; here it is a bug),
//     non-finite/non-positive resolution, non-finite origin, and thresholds with which the written
//     file would not load back as written: required 1/255 < free_thresh <= 50/255 (≈0.19608)
//     <= occupied_thresh < 1. (E.g. nav2's default free_thresh 0.25 would turn every unknown
//     pixel 205, p = 50/255, into free space on load — so we refuse it.)
//
// ── load_map ────────────────────────────────────────────────────────────────────────────────────
//   * YAML keys: required image, resolution, origin, negate, occupied_thresh, free_thresh (as in
//     map_server and nav2, which both fail without them); optional mode = trinary (default) |
//     scale | raw (case-sensitive, as in map_server). Any other key, or a duplicate key, is an
//     error naming the key and listing the known keys. negate accepts 0/1 and YAML booleans.
//   * `image` is resolved relative to the YAML file's directory unless absolute.
//   * Validation: resolution finite and > 0; origin a sequence of exactly 3 finite numbers
//     [x, y, yaw]; thresholds finite, in [0, 1] and free_thresh < occupied_thresh.
//   * Pixel value v with PGM maxval m (shade = v/m, as GraphicsMagick normalises it for nav2):
//       p = (m − v)/m, or v/m when negate (for m = 255 exactly map_server's (255 − v)/255).
//       trinary: p > occupied_thresh → 100; p < free_thresh → 0; otherwise −1.
//       scale:   the same, but in-between → rint((p − free)/(occupied − free) · 100) (nav2; ROS 1
//                used 1 + 98·ratio). PGM has no alpha, so the "transparent → −1" rule never fires.
//       raw:     q = round(v·255/m) (= v for m = 255); 0..100 → q, else −1 (nav2; negate is ignored
//                in raw mode like nav2 does — ROS 1 applied it and wrapped values > 127 into int8).
//     Row 0 of the image becomes the grid's top row.
//   * PGM: "P5" (binary) or "P2" (plain/ASCII); '#' comments to end of line anywhere in the header
//     (and, for P2, between samples, as libnetpbm allows). maxval must be 1..255; any such maxval
//     is accepted and scaled as above; 16-bit PGMs (maxval > 255) are rejected. A sample > maxval,
//     truncated pixel data, width/height of 0 or above kMaxMapDimension are errors. Bytes after
//     the raster are ignored (netpbm allows several images per file). Other formats (PNG, BMP…)
//     are not supported and are reported as "not a PGM".
//
// All errors are MapIoError (a std::runtime_error) with a message naming the file, and the YAML key
// where one is involved, e.g. "load_map: /maps/a.yaml: key 'resolution': must be > 0 (got -1)".
#include <stdexcept>
#include <string>

#include "mavi/mapping/occupancy_grid.hpp"

namespace mavi::mapping {

// Largest accepted image/grid width and height (cells), on load and on save.
inline constexpr int kMaxMapDimension = 20000;

struct MapFileOptions {
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  bool negate = false;
};  // map_server defaults

class MapIoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes <stem>.pgm and <stem>.yaml (see above). Throws MapIoError.
void save_map(const OccupancyGrid& grid, const std::string& yaml_path,
              const MapFileOptions& options = {});

// Reads a map_server YAML file and the PGM image it names (see above). Throws MapIoError.
OccupancyGrid load_map(const std::string& yaml_path);

}  // namespace mavi::mapping
