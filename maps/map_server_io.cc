#include "maps/map_server_io.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <system_error>

namespace autochair::maps {
namespace {

namespace fs = std::filesystem;
using nav::Result;
using nav::Status;

// Larger images are refused before allocating: a corrupt header must not exhaust memory.
constexpr long long kMaxPixels = 1LL << 28;

Result<std::string> ReadWholeFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    return Status::Error("file_not_found", what + " '" + path + "' does not exist");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error("file_not_found", "cannot open " + what + " '" + path + "'");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return Status::Error("file_not_found", "cannot read " + what + " '" + path + "'");
  return bytes;
}

Status FieldError(const std::string& path, const std::string& key, const std::string& why) {
  return Status::Error("bad_map_field", path + ": field '" + key + "' " + why);
}

// A required scalar converted to T, or a typed error naming the field.
template <typename T>
Result<T> RequiredScalar(const YAML::Node& doc, const std::string& path, const std::string& key) {
  const YAML::Node node = doc[key];
  if (!node) return Status::Error("missing_map_field", path + ": missing field '" + key + "'");
  if (!node.IsScalar()) return FieldError(path, key, "is not a scalar");
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    return FieldError(path, key, "has a bad value '" + node.Scalar() + "'");
  }
}

Result<bool> ParseNegate(const YAML::Node& doc, const std::string& path) {
  const YAML::Node node = doc["negate"];
  if (!node) return Status::Error("missing_map_field", path + ": missing field 'negate'");
  if (node.IsScalar()) {
    // map_server writes 0 or 1; YAML booleans are accepted too.
    if (node.Scalar() == "0") return false;
    if (node.Scalar() == "1") return true;
    bool b = false;
    if (YAML::convert<bool>::decode(node, b)) return b;
  }
  return FieldError(path, "negate", "must be 0 or 1");
}

Result<Eigen::Vector2d> ParseOrigin(const YAML::Node& doc, const std::string& path) {
  const YAML::Node node = doc["origin"];
  if (!node) return Status::Error("missing_map_field", path + ": missing field 'origin'");
  if (!node.IsSequence() || node.size() != 3) {
    return FieldError(path, "origin", "must be a list [x, y, yaw]");
  }
  double v[3];
  for (std::size_t i = 0; i < 3; ++i) {
    try {
      v[i] = node[i].as<double>();
    } catch (const YAML::Exception&) {
      return FieldError(path, "origin", "has a non-number at position " + std::to_string(i));
    }
    if (!std::isfinite(v[i])) return FieldError(path, "origin", "is not finite");
  }
  // A rotated map would need a rotated grid; nothing downstream supports one.
  if (std::abs(v[2]) > 1e-9) {
    return Status::Error("unsupported_map", path + ": field 'origin' has yaw " +
                                                std::to_string(v[2]) +
                                                " rad; only unrotated maps (yaw 0) are supported");
  }
  return Eigen::Vector2d(v[0], v[1]);
}

// Reads the PGM header token by token: whitespace separated, '#' comments to end of line.
class PgmHeaderReader {
 public:
  explicit PgmHeaderReader(std::string_view bytes) : bytes_(bytes) {}

  std::optional<long long> NextNumber() {
    SkipSpaceAndComments();
    long long value = 0;
    const char* first = bytes_.data() + pos_;
    const char* last = bytes_.data() + bytes_.size();
    auto [ptr, ec] = std::from_chars(first, last, value);
    if (ec != std::errc() || ptr == first) return std::nullopt;
    pos_ += static_cast<std::size_t>(ptr - first);
    return value;
  }
  std::size_t pos() const { return pos_; }
  void Skip(std::size_t n) { pos_ += n; }
  bool AtSpace() const {
    return pos_ < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[pos_]));
  }

 private:
  void SkipSpaceAndComments() {
    while (pos_ < bytes_.size()) {
      if (std::isspace(static_cast<unsigned char>(bytes_[pos_]))) {
        ++pos_;
      } else if (bytes_[pos_] == '#') {
        while (pos_ < bytes_.size() && bytes_[pos_] != '\n') ++pos_;
      } else {
        break;
      }
    }
  }
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

std::uint8_t ScaleSample(long long v, long long maxval) {
  if (maxval == 255) return static_cast<std::uint8_t>(v);
  return static_cast<std::uint8_t>((v * 255 + maxval / 2) / maxval);
}

std::string ShortestNumber(double v) {
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, ptr) : std::to_string(v);
}

// Writes to `path`.tmp then renames over `path`.
Status WriteAtomically(const fs::path& path, const std::string& bytes) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out || !out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())) ||
        !out.flush()) {
      std::error_code ignored;
      fs::remove(tmp, ignored);
      return Status::Error("map_write_failed", "cannot write '" + tmp.string() + "'");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    return Status::Error("map_write_failed",
                         "cannot rename onto '" + path.string() + "': " + ec.message());
  }
  return Status::Ok();
}

}  // namespace

Result<MapServerMetadata> ReadMapServerYaml(const std::string& yaml_path) {
  auto text = ReadWholeFile(yaml_path, "map YAML");
  if (!text.ok()) return text.status();
  return ParseMapServerYaml(*text, yaml_path);
}

Result<MapServerMetadata> ParseMapServerYaml(const std::string& text,
                                             const std::string& yaml_path) {
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return Status::Error("bad_map_yaml", yaml_path + ": " + e.what());
  }
  if (!doc.IsMap()) return Status::Error("bad_map_yaml", yaml_path + ": not a YAML mapping");

  MapServerMetadata meta;
  auto image = RequiredScalar<std::string>(doc, yaml_path, "image");
  if (!image.ok()) return image.status();
  if (image->empty()) return FieldError(yaml_path, "image", "is empty");
  meta.image = *image;

  auto resolution = RequiredScalar<double>(doc, yaml_path, "resolution");
  if (!resolution.ok()) return resolution.status();
  if (!(*resolution > 0) || !std::isfinite(*resolution)) {
    return FieldError(yaml_path, "resolution", "must be a positive number of metres per cell");
  }
  meta.resolution = *resolution;

  auto origin = ParseOrigin(doc, yaml_path);
  if (!origin.ok()) return origin.status();
  meta.origin = *origin;

  auto negate = ParseNegate(doc, yaml_path);
  if (!negate.ok()) return negate.status();
  meta.negate = *negate;

  for (auto [key, field] :
       {std::pair<const char*, double*>{"occupied_thresh", &meta.occupied_thresh},
        {"free_thresh", &meta.free_thresh}}) {
    auto v = RequiredScalar<double>(doc, yaml_path, key);
    if (!v.ok()) return v.status();
    if (!(*v >= 0 && *v <= 1)) return FieldError(yaml_path, key, "must be within [0, 1]");
    *field = *v;
  }
  if (meta.free_thresh > meta.occupied_thresh) {
    return FieldError(yaml_path, "free_thresh", "is above occupied_thresh");
  }

  if (doc["mode"]) {
    auto mode = RequiredScalar<std::string>(doc, yaml_path, "mode");
    if (!mode.ok()) return mode.status();
    if (*mode == "trinary") {
      meta.mode = MapServerMode::kTrinary;
    } else if (*mode == "scale") {
      meta.mode = MapServerMode::kScale;
    } else if (*mode == "raw") {
      meta.mode = MapServerMode::kRaw;
    } else {
      return FieldError(yaml_path, "mode", "'" + *mode + "' is not trinary, scale or raw");
    }
  }
  return meta;
}

Result<GrayImage> DecodePgm(std::string_view bytes, const std::string& name) {
  auto bad = [&](const std::string& why) {
    return Status::Error("bad_map_image", name + ": " + why);
  };
  if (LooksLikePng(bytes)) return bad("a PNG image, not a PGM");
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != '5' && bytes[1] != '2')) {
    return bad("not a PGM image (expected magic P5 or P2)");
  }
  const bool ascii = bytes[1] == '2';
  PgmHeaderReader reader(bytes);
  reader.Skip(2);
  if (!reader.AtSpace()) return bad("bad header after the magic number");
  const auto width = reader.NextNumber();
  const auto height = reader.NextNumber();
  const auto maxval = reader.NextNumber();
  if (!width || !height || !maxval) return bad("bad header (expected width, height and maxval)");
  // Each side first: the product of two header numbers can overflow.
  if (*width <= 0 || *height <= 0 || *width > kMaxPixels || *height > kMaxPixels ||
      *width * *height > kMaxPixels) {
    return bad("bad header: image size " + std::to_string(*width) + " x " +
               std::to_string(*height));
  }
  if (*maxval <= 0 || *maxval > 65535) {
    return bad("bad header: maxval " + std::to_string(*maxval) + " outside 1..65535");
  }
  GrayImage image;
  image.width = static_cast<int>(*width);
  image.height = static_cast<int>(*height);
  const std::size_t count = static_cast<std::size_t>(*width * *height);
  image.pixels.resize(count);
  if (ascii) {
    for (std::size_t i = 0; i < count; ++i) {
      const auto v = reader.NextNumber();
      if (!v) {
        return bad("truncated pixel data: " + std::to_string(i) + " of " + std::to_string(count) +
                   " samples");
      }
      if (*v < 0 || *v > *maxval) return bad("sample " + std::to_string(i) + " above maxval");
      image.pixels[i] = ScaleSample(*v, *maxval);
    }
    return image;
  }
  // Exactly one whitespace byte separates the header from the binary samples.
  if (!reader.AtSpace()) return bad("bad header: no whitespace before the pixel data");
  reader.Skip(1);
  const std::size_t sample_bytes = *maxval > 255 ? 2 : 1;
  const std::size_t available = bytes.size() - reader.pos();
  if (available < count * sample_bytes) {
    return bad("truncated pixel data: expected " + std::to_string(count * sample_bytes) +
               " bytes, found " + std::to_string(available));
  }
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data() + reader.pos());
  for (std::size_t i = 0; i < count; ++i) {
    const long long v = sample_bytes == 2
                            ? (static_cast<long long>(data[2 * i]) << 8) | data[2 * i + 1]
                            : static_cast<long long>(data[i]);
    if (v > *maxval) return bad("sample " + std::to_string(i) + " above maxval");
    image.pixels[i] = ScaleSample(v, *maxval);
  }
  return image;
}

std::int8_t PixelToOccupancy(std::uint8_t pixel, const MapServerMetadata& meta) {
  const int value = meta.negate ? 255 - pixel : pixel;
  if (meta.mode == MapServerMode::kRaw) {
    return value <= 100 ? static_cast<std::int8_t>(value) : nav::kCellUnknown;
  }
  // White is free: the darker the pixel, the likelier the cell is occupied.
  const double occ = (255 - value) / 255.0;
  if (occ > meta.occupied_thresh) return nav::kCellOccupied;
  if (occ < meta.free_thresh) return nav::kCellFree;
  if (meta.mode == MapServerMode::kTrinary) return nav::kCellUnknown;
  const double ratio = (occ - meta.free_thresh) / (meta.occupied_thresh - meta.free_thresh);
  return static_cast<std::int8_t>(1 + std::lround(98 * ratio));
}

Result<nav::Grid> LoadMapServerMap(const std::string& yaml_path) {
  auto meta = ReadMapServerYaml(yaml_path);
  if (!meta.ok()) return meta.status();
  const fs::path image_path = fs::path(meta->image).is_absolute()
                                  ? fs::path(meta->image)
                                  : fs::path(yaml_path).parent_path() / meta->image;
  auto bytes = ReadWholeFile(image_path.string(), "map image (field 'image' of " + yaml_path + ")");
  if (!bytes.ok()) return bytes.status();
  auto image = DecodeMapImage(*bytes, image_path.string());
  if (!image.ok()) return image.status();
  return GridFromImage(*image, *meta);
}

Result<GrayImage> DecodeMapImage(std::string_view bytes, const std::string& name) {
  return LooksLikePng(bytes) ? DecodePng(bytes, name) : DecodePgm(bytes, name);
}

std::string EncodePgm(const GrayImage& image) {
  std::string pgm = "P5\n# autochair map\n" + std::to_string(image.width) + " " +
                    std::to_string(image.height) + "\n255\n";
  pgm.append(image.pixels.begin(), image.pixels.end());
  return pgm;
}

nav::Grid GridFromImage(const GrayImage& image, const MapServerMetadata& meta) {
  nav::Grid grid(meta.origin, meta.resolution, image.width, image.height);
  std::int8_t lut[256];
  for (int p = 0; p < 256; ++p) lut[p] = PixelToOccupancy(static_cast<std::uint8_t>(p), meta);
  for (int row = 0; row < image.height; ++row) {
    const std::uint8_t* src = &image.pixels[static_cast<std::size_t>(row) * image.width];
    const int y = image.height - 1 - row;  // the image's top row is the map's top
    for (int x = 0; x < image.width; ++x) grid.at({x, y}) = lut[src[x]];
  }
  return grid;
}

GrayImage ImageFromGrid(const nav::Grid& grid, const MapServerMetadata& meta) {
  // value (-1..100, offset by 1) -> pixel; map_saver's pixels first, then any exact match,
  // then the pixel whose value is nearest.
  int pixel_of[102];
  int error_of[102];
  for (int v = 0; v < 102; ++v) error_of[v] = 1 << 20;
  auto offer = [&](int pixel) {
    const int value = PixelToOccupancy(static_cast<std::uint8_t>(pixel), meta);
    for (int v = 0; v < 102; ++v) {
      const int err = std::abs(value - (v - 1)) * 2 + ((value < 0) != (v == 0) ? 1000 : 0);
      if (err < error_of[v]) {
        error_of[v] = err;
        pixel_of[v] = pixel;
      }
    }
  };
  for (int p : {254, 0, 205}) offer(meta.negate ? 255 - p : p);
  for (int p = 0; p < 256; ++p) offer(p);
  if (meta.mode == MapServerMode::kTrinary) {
    // Graded values have no trinary pixel: map_saver's rule (<= 25 free, >= 65 occupied).
    for (int v = 1; v < 100; ++v) {
      pixel_of[v + 1] = v <= 25 ? pixel_of[1] : v >= 65 ? pixel_of[101] : pixel_of[0];
    }
  } else if (error_of[0] != 0) {
    // Scale has no unknown pixel; a mid grey (graded, never free) is the least wrong.
    pixel_of[0] = meta.negate ? 50 : 205;
  }
  GrayImage image;
  image.width = grid.width();
  image.height = grid.height();
  image.pixels.resize(grid.cells().size());
  for (int y = 0; y < grid.height(); ++y) {
    const std::size_t row = static_cast<std::size_t>(grid.height() - 1 - y);
    for (int x = 0; x < grid.width(); ++x) {
      const int v = std::clamp<int>(grid.at({x, y}), -1, 100);
      image.pixels[row * grid.width() + x] = static_cast<std::uint8_t>(pixel_of[v + 1]);
    }
  }
  return image;
}

std::string MapServerYaml(const MapServerMetadata& meta) {
  const char* mode = meta.mode == MapServerMode::kScale ? "scale"
                     : meta.mode == MapServerMode::kRaw ? "raw"
                                                        : "trinary";
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "image" << YAML::Value << meta.image;
  out << YAML::Key << "mode" << YAML::Value << mode;
  out << YAML::Key << "resolution" << YAML::Value << ShortestNumber(meta.resolution);
  out << YAML::Key << "origin" << YAML::Value << YAML::Flow << YAML::BeginSeq
      << ShortestNumber(meta.origin.x()) << ShortestNumber(meta.origin.y()) << "0.0"
      << YAML::EndSeq;
  out << YAML::Key << "negate" << YAML::Value << (meta.negate ? "1" : "0");
  out << YAML::Key << "occupied_thresh" << YAML::Value << ShortestNumber(meta.occupied_thresh);
  out << YAML::Key << "free_thresh" << YAML::Value << ShortestNumber(meta.free_thresh);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

Status SaveMapServerMap(const nav::Grid& grid, const std::string& yaml_path) {
  return SaveMapServerMap(grid, yaml_path, MapServerMetadata{}, MapImageFormat::kPgm);
}

Status SaveMapServerMap(const nav::Grid& grid, const std::string& yaml_path,
                        const MapServerMetadata& meta, MapImageFormat format) {
  if (grid.width() <= 0 || grid.height() <= 0) {
    return Status::Error("map_write_failed", "cannot save an empty grid to '" + yaml_path + "'");
  }
  const fs::path yaml(yaml_path);
  const fs::path image_name =
      yaml.filename().replace_extension(format == MapImageFormat::kPng ? ".png" : ".pgm");
  const fs::path image_path = yaml.parent_path() / image_name;
  MapServerMetadata out = meta;
  out.image = image_name.string();
  out.origin = grid.origin();
  out.resolution = grid.resolution();
  const GrayImage image = ImageFromGrid(grid, out);
  std::string bytes;
  if (format == MapImageFormat::kPng) {
    auto png = EncodePng(image);
    if (!png.ok()) return png.status();
    bytes = std::move(png).value();
  } else {
    bytes = EncodePgm(image);
  }
  if (Status s = WriteAtomically(image_path, bytes); !s.ok()) return s;
  return WriteAtomically(yaml, MapServerYaml(out));
}

}  // namespace autochair::maps
