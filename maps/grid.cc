#include "maps/grid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <yaml-cpp/yaml.h>

#include <png.h>

#include "geometry/errors.h"

namespace echoloc {
namespace {

namespace fs = std::filesystem;

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// The whole file, at most `limit` bytes; errors name `source`.
std::string slurp(const std::string& path, std::size_t limit, const std::string& source) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(source + "cannot be read: " + std::strerror(errno));
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (!ec && size > limit)
    throw InputError(source + "file of " + std::to_string(size) + " bytes exceeds the limit of " +
                     std::to_string(limit) + " bytes");
  std::string text;
  text.resize(std::size_t(ec ? 0 : size));
  in.read(text.data(), std::streamsize(text.size()));
  if (std::size_t(in.gcount()) != text.size()) throw InputError(source + "read failed");
  return text;
}

// Grey image, row 0 at the top.
struct Grey {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;
};

void check_size(std::size_t w, std::size_t h, const GridLimits& limits, const std::string& source) {
  if (w == 0 || h == 0)
    throw InputError(source + "image has no pixels (" + std::to_string(w) + " x " + std::to_string(h) + ")");
  if (w > limits.max_cells || h > limits.max_cells || w * h > limits.max_cells)
    throw InputError(source + "image of " + std::to_string(w) + " x " + std::to_string(h) +
                     " pixels exceeds the limit of " + std::to_string(limits.max_cells) + " cells");
}

// PGM P5: "P5" width height maxval, separated by whitespace and # comments, one whitespace
// byte, then width x height bytes (maxval < 256).
Grey decode_pgm(const std::string& data, const GridLimits& limits, const std::string& source) {
  std::size_t at = 2;
  auto field = [&](const char* what) -> std::size_t {
    for (;;) {
      while (at < data.size() && std::isspace(static_cast<unsigned char>(data[at]))) ++at;
      if (at < data.size() && data[at] == '#') {
        while (at < data.size() && data[at] != '\n') ++at;
        continue;
      }
      break;
    }
    std::size_t v = 0, digits = 0;
    while (at < data.size() && std::isdigit(static_cast<unsigned char>(data[at])) && digits < 12)
      v = 10 * v + std::size_t(data[at++] - '0'), ++digits;
    if (digits == 0 || digits >= 12) throw InputError(source + "PGM header: bad or missing " + what);
    return v;
  };
  const std::size_t w = field("width"), h = field("height"), maxval = field("maxval");
  if (maxval == 0) throw InputError(source + "PGM header: maxval is 0");
  if (maxval > 255)
    throw InputError(source + "16-bit PGM (maxval " + std::to_string(maxval) +
                     ") is not supported: save the map as an 8-bit PGM (maxval 255)");
  if (at >= data.size() || !std::isspace(static_cast<unsigned char>(data[at])))
    throw InputError(source + "PGM header: no whitespace after maxval");
  ++at;
  check_size(w, h, limits, source);
  const std::size_t need = w * h, have = data.size() - at;
  if (have < need)
    throw InputError(source + "truncated PGM: " + std::to_string(have) + " of " + std::to_string(need) +
                     " pixel bytes");
  Grey g{int(w), int(h), std::vector<std::uint8_t>(data.begin() + at, data.begin() + at + need)};
  if (maxval != 255)
    for (std::uint8_t& v : g.pixels) v = std::uint8_t(std::min<std::size_t>(255, v * 255 / maxval));
  return g;
}

Grey decode_png(const std::string& data, const GridLimits& limits, const std::string& source) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, data.data(), data.size()))
    throw InputError(source + "undecodable PNG: " + image.message);
  struct Free {
    png_image* i;
    ~Free() { png_image_free(i); }
  } free_on_exit{&image};
  check_size(image.width, image.height, limits, source);
  image.format = PNG_FORMAT_GA;  // grey and alpha; alpha is ignored (map_server's trinary mode)
  std::vector<std::uint8_t> ga(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, ga.data(), 0, nullptr))
    throw InputError(source + "undecodable PNG: " + image.message);
  Grey g{int(image.width), int(image.height), std::vector<std::uint8_t>(std::size_t(image.width) * image.height)};
  for (std::size_t k = 0; k < g.pixels.size(); ++k) g.pixels[k] = ga[2 * k];
  return g;
}

Grey decode_image(const std::string& data, const GridLimits& limits, const std::string& source) {
  if (data.size() >= 8 && std::memcmp(data.data(), "\x89PNG\r\n\x1a\n", 8) == 0)
    return decode_png(data, limits, source);
  if (data.size() >= 2 && data[0] == 'P' && data[1] == '5') return decode_pgm(data, limits, source);
  if (data.size() >= 2 && data[0] == 'P' && data[1] >= '1' && data[1] <= '7')
    throw InputError(source + "netpbm type P" + std::string(1, data[1]) +
                     " is not supported (expected a P5 PGM or a PNG)");
  throw InputError(source + "not a PGM (P5) or PNG image");
}

// A YAML value as T; InputError naming the key otherwise.
template <class T>
T as(const YAML::Node& node, const std::string& key, const std::string& source, const char* what) {
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(source + "\"" + key + "\" must be " + what);
  }
}

double finite_number(const YAML::Node& node, const std::string& key, const std::string& source) {
  if (!node.IsScalar()) throw InputError(source + "\"" + key + "\" must be a number");
  const double v = as<double>(node, key, source, "a number");
  if (!std::isfinite(v)) throw InputError(source + "\"" + key + "\" must be a finite number");
  return v;
}

// The YAML's fields into `out` (resolution, origin, thresholds); the image's name, negate, mode.
struct Fields {
  std::string image, mode = "trinary";
  bool negate = false;
};
Fields read_fields(const std::string& yaml_path, const GridLimits& limits, GridRead& out) {
  const std::string src = yaml_path + ": ";
  const std::string text = slurp(yaml_path, std::min<std::size_t>(limits.max_file_bytes, 1u << 20), src);
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(src + "not YAML: " + e.msg + " (line " + std::to_string(e.mark.line + 1) + ")");
  }
  if (!doc.IsMap()) throw InputError(src + "top level must be a YAML mapping (image, resolution, origin, ...)");
  for (const char* key : {"image", "resolution"})
    if (!doc[key]) throw InputError(src + "\"" + std::string(key) + "\" is missing");
  if (!doc["image"].IsScalar()) throw InputError(src + "\"image\" must be a file name");
  const std::string image = doc["image"].as<std::string>();
  if (image.empty()) throw InputError(src + "\"image\" is empty");

  OccupancyGrid& grid = out.grid;
  GridReport& report = out.report;
  grid.resolution = finite_number(doc["resolution"], "resolution", src);
  if (!(grid.resolution > 0.0))
    throw InputError(src + "\"resolution\" = " + number(grid.resolution) + " must be positive");
  if (grid.resolution < 1e-4 || grid.resolution > 100.0)
    throw InputError(src + "\"resolution\" = " + number(grid.resolution) + " is outside [0.0001, 100] metres per cell");
  if (const YAML::Node o = doc["origin"]) {
    if (!o.IsSequence() || o.size() != 3) throw InputError(src + "\"origin\" must be [x, y, yaw]");
    grid.origin = {finite_number(o[0], "origin", src), finite_number(o[1], "origin", src),
                   finite_number(o[2], "origin", src)};
    if (std::abs(grid.origin.x) > 1e6 || std::abs(grid.origin.y) > 1e6)
      throw InputError(src + "\"origin\" exceeds the coordinate limit of 1e6 m");
  }
  bool negate = false;
  if (const YAML::Node n = doc["negate"]) {
    const double v = finite_number(n, "negate", src);
    if (v != 0.0 && v != 1.0) throw InputError(src + "\"negate\" must be 0 or 1");
    negate = v == 1.0;
  }
  if (const YAML::Node t = doc["occupied_thresh"]) report.occupied_thresh = finite_number(t, "occupied_thresh", src);
  if (const YAML::Node t = doc["free_thresh"]) report.free_thresh = finite_number(t, "free_thresh", src);
  if (!(report.free_thresh >= 0.0 && report.free_thresh <= report.occupied_thresh && report.occupied_thresh <= 1.0))
    throw InputError(src + "thresholds must satisfy 0 <= free_thresh <= occupied_thresh <= 1");
  std::string mode = "trinary";
  if (const YAML::Node m = doc["mode"]) mode = as<std::string>(m, "mode", src, "trinary, scale or raw");
  if (mode != "trinary" && mode != "scale" && mode != "raw")
    throw InputError(src + "\"mode\" '" + mode + "' is not supported (expected trinary, scale or raw)");
  return {image, mode, negate};
}

// The cells from the grey image by the thresholds (and the grey-wall decision, above).
void classify(const Grey& grey, const Fields& f, const GridReadConfig& config, GridRead& out) {
  OccupancyGrid& grid = out.grid;
  GridReport& report = out.report;
  const std::string& mode = f.mode;
  const bool negate = f.negate;
  // Occupancy of each grey value, and the histogram the grey-wall decision reads.
  std::array<double, 256> p{};
  for (int v = 0; v < 256; ++v)
    p[v] = mode == "raw" ? (v <= 100 ? v / 100.0 : -1.0) : negate ? v / 255.0 : (255.0 - v) / 255.0;
  std::array<std::size_t, 256> count{};
  for (std::uint8_t v : grey.pixels) ++count[v];
  report.occupied_used = report.occupied_thresh;
  for (int v = 0; v < 256; ++v) {
    if (p[v] > report.occupied_thresh) report.occupied_stated += count[v];
    const bool unknown = p[v] < 0.0 || (p[v] >= report.free_thresh && p[v] <= report.occupied_thresh);
    if (unknown && count[v] > 0 && (report.unknown_grey < 0 || count[v] > count[report.unknown_grey]))
      report.unknown_grey = v;
  }
  if (mode != "raw" && report.unknown_grey >= 0) {
    const double fill = p[report.unknown_grey];
    for (int v = 0; v < 256; ++v)
      if (p[v] > fill + config.grey_margin) report.darker += count[v];
    if (report.darker > 0 && 2 * report.occupied_stated < report.darker &&
        fill + config.grey_margin < report.occupied_thresh)
      report.occupied_used = fill + config.grey_margin;
  }
  std::array<Cell, 256> cls{};
  for (int v = 0; v < 256; ++v)
    cls[v] = p[v] < 0.0                    ? Cell::Unknown
             : p[v] > report.occupied_used ? Cell::Occupied
             : p[v] < report.free_thresh   ? Cell::Free
                                           : Cell::Unknown;
  grid.width = grey.width;
  grid.height = grey.height;
  grid.cells.resize(std::size_t(grid.width) * grid.height);
  for (int j = 0; j < grid.height; ++j) {
    const std::uint8_t* row = grey.pixels.data() + std::size_t(grid.height - 1 - j) * grid.width;
    Cell* cells = grid.cells.data() + std::size_t(j) * grid.width;
    for (int i = 0; i < grid.width; ++i) cells[i] = cls[row[i]];
  }
  for (int v = 0; v < 256; ++v)
    (cls[v] == Cell::Free ? report.free : cls[v] == Cell::Occupied ? report.occupied : report.unknown) += count[v];

  std::ostringstream d;
  if (report.occupied_used < report.occupied_thresh) {
    d << "grey walls: occupied_thresh " << number(report.occupied_thresh) << " marks " << report.occupied_stated
      << " pixels occupied but " << report.darker << " are darker than the unknown grey " << report.unknown_grey
      << " by over " << number(config.grey_margin) << "; occupied threshold lowered to " << number(report.occupied_used)
      << " (grey below " << number(255.0 * (1.0 - report.occupied_used)) << ")";
  } else {
    d << "thresholds as stated (occupied above " << number(report.occupied_thresh) << ", free below "
      << number(report.free_thresh) << ")";
  }
  report.decision = d.str();
}

}  // namespace

GridRead read_grid(const std::string& yaml_path, const GridLimits& limits, const GridReadConfig& config) {
  const std::string src = yaml_path + ": ";
  GridRead out;
  const Fields f = read_fields(yaml_path, limits, out);
  const std::string& image = f.image;
  const fs::path image_path =
      fs::path(image).is_absolute() ? fs::path(image) : fs::path(yaml_path).parent_path() / image;
  out.report.image = image_path.string();
  const std::string isrc = src + "image '" + image + "': ";
  const Grey grey = decode_image(slurp(image_path.string(), limits.max_file_bytes, isrc), limits, isrc);

  classify(grey, f, config, out);
  return out;
}

void write_grid(const OccupancyGrid& grid, const std::string& yaml_path) {
  fs::path pgm = fs::path(yaml_path);
  pgm.replace_extension(".pgm");
  {
    std::ofstream out(pgm, std::ios::binary);
    out << "P5\n# echoloc map rasterize\n" << grid.width << " " << grid.height << "\n255\n";
    std::vector<char> row(std::size_t(std::max(grid.width, 0)));
    for (int j = grid.height - 1; j >= 0; --j) {
      for (int i = 0; i < grid.width; ++i) {
        const Cell c = grid.at(i, j);
        row[i] = char(c == Cell::Occupied ? 0 : c == Cell::Free ? 254 : 205);
      }
      out.write(row.data(), std::streamsize(row.size()));
    }
    if (!out.flush()) throw InputError(pgm.string() + ": write failed");
  }
  std::ofstream yaml(yaml_path);
  yaml << "image: " << pgm.filename().string() << "\nresolution: " << number(grid.resolution) << "\norigin: ["
       << number(grid.origin.x) << ", " << number(grid.origin.y) << ", " << number(grid.origin.theta)
       << "]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  if (!yaml.flush()) throw InputError(yaml_path + ": write failed");
}

}  // namespace echoloc
