#include "hw/sim/world_loader.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string_view>
#include <utility>

namespace autochair::hw::sim {
namespace {

using nav::Status;
using nlohmann::json;

constexpr std::string_view kFormat = "autochair-world/1";
constexpr const char* kInvalidWorld = "invalid_world";

using Keys = std::initializer_list<std::string_view>;

// The spelling of each material in the format, in the order the spec's table lists them.
constexpr std::pair<std::string_view, Material> kMaterials[] = {
    {"paint", Material::kPaint}, {"wood", Material::kWood},   {"fabric", Material::kFabric},
    {"metal", Material::kMetal}, {"glass", Material::kGlass}, {"black", Material::kBlack},
    {"plain", Material::kPlain},
};

std::string MaterialList() {
  std::string list;
  for (const auto& [name, material] : kMaterials) {
    if (!list.empty()) list += ", ";
    list += name;
  }
  return list;
}

// A number as a message shows it: "0.81", "-2", "1e+09".
std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string Quoted(const std::string& s) { return "\"" + s + "\""; }

// The JSON path of a member: Member("doors[2]", "left") is "doors[2].left".
std::string Member(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string Element(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

// A JSON object being read and where it sits in the document.
struct Node {
  const json& value;
  std::string path;

  const json* Get(std::string_view key) const {
    auto it = value.find(key);
    return it == value.end() ? nullptr : &*it;
  }
  std::string PathOf(std::string_view key) const { return Member(path, key); }
};

enum class Need { kOptional, kRequired };

// [bottom, top] heights of a primitive, m.
struct ZRange {
  double bottom = 0.0;
  double top = 0.0;
};

// Reads values out of JSON and keeps the first problem it meets; once it has one, every
// further read does nothing, so the world readers below are straight lines of reads and the
// error reported is the first one in reading order. Each read returns true when the value was
// present and valid (and so stored).
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  bool ok() const { return status_.ok(); }
  const Status& status() const { return status_; }

  void Fail(const std::string& path, const std::string& problem) {
    if (!ok()) return;
    status_ =
        Status::Error(kInvalidWorld, source_ + ": " + (path.empty() ? "" : path + ": ") + problem);
  }

  // Checks that `node` is an object whose keys are all among `keys`.
  bool Object(const Node& node, Keys keys) {
    if (!ok()) return false;
    if (!node.value.is_object()) {
      Fail(node.path, "expected an object");
      return false;
    }
    for (const auto& [key, value] : node.value.items()) {
      bool known = false;
      for (std::string_view k : keys) known = known || k == key;
      if (!known) {
        std::string list;
        for (std::string_view k : keys) list += (list.empty() ? "" : ", ") + std::string(k);
        Fail(node.PathOf(key), "unknown key (known keys: " + list + ")");
        return false;
      }
    }
    return true;
  }

  // Reads node[key] into `out`; an absent key leaves `out` as it is unless it is required.
  template <typename T>
  bool Field(const Node& node, std::string_view key, T& out, Need need = Need::kOptional) {
    if (!ok()) return false;
    const json* v = node.Get(key);
    if (v == nullptr) {
      if (need == Need::kRequired) Fail(node.PathOf(key), "missing (required)");
      return false;
    }
    return Value(*v, node.PathOf(key), out);
  }

  // Field for a number that must be > 0 (sizes, thicknesses, radii, depths).
  bool Positive(const Node& node, std::string_view key, double& out, Need need = Need::kOptional) {
    if (!Field(node, key, out, need)) return false;
    if (out > 0) return true;
    Fail(node.PathOf(key), "must be > 0, got " + Num(out));
    return false;
  }

  // Field for a number that must be >= 0 (speeds, pauses).
  bool NonNegative(const Node& node, std::string_view key, double& out) {
    if (!Field(node, key, out)) return false;
    if (out >= 0) return true;
    Fail(node.PathOf(key), "must be >= 0, got " + Num(out));
    return false;
  }

  // Field for a string that must not be empty (names other things refer to).
  bool Name(const Node& node, std::string_view key, std::string& out) {
    if (!Field(node, key, out, Need::kRequired)) return false;
    if (!out.empty()) return true;
    Fail(node.PathOf(key), "must not be empty");
    return false;
  }

  // Field for a string that must be one of two spellings; returns the index of the one found.
  std::optional<int> Choice(const Node& node, std::string_view key, std::string_view first,
                            std::string_view second) {
    std::string s;
    if (!Field(node, key, s)) return std::nullopt;
    if (s == first) return 0;
    if (s == second) return 1;
    Fail(node.PathOf(key), "expected \"" + std::string(first) + "\" or \"" + std::string(second) +
                               "\", got " + Quoted(s));
    return std::nullopt;
  }

 private:
  bool Value(const json& v, const std::string& path, double& out) {
    if (!v.is_number()) {
      Fail(path, "expected a number");
      return false;
    }
    const double d = v.get<double>();
    if (!std::isfinite(d)) {
      Fail(path, "expected a finite number");
      return false;
    }
    out = d;
    return true;
  }

  // Reads an array of exactly `n` finite numbers; `shape` says what was expected ("[x, y]").
  bool Numbers(const json& v, const std::string& path, std::size_t n, const char* shape,
               double* out) {
    if (!v.is_array() || v.size() != n) {
      Fail(path, std::string("expected ") + shape);
      return false;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!v[i].is_number() || !std::isfinite(v[i].get<double>())) {
        Fail(path, std::string("expected ") + shape + " of finite numbers");
        return false;
      }
      out[i] = v[i].get<double>();
    }
    return true;
  }

  bool Value(const json& v, const std::string& path, Eigen::Vector2d& out) {
    double xy[2];
    if (!Numbers(v, path, 2, "[x, y]", xy)) return false;
    out = {xy[0], xy[1]};
    return true;
  }

  bool Value(const json& v, const std::string& path, nav::Pose2& out) {
    double p[3];
    if (!Numbers(v, path, 3, "[x, y, yaw]", p)) return false;
    out = nav::Pose2(p[0], p[1], p[2]);
    return true;
  }

  bool Value(const json& v, const std::string& path, ZRange& out) {
    double z[2];
    if (!Numbers(v, path, 2, "[bottom, top]", z)) return false;
    if (!(z[0] < z[1])) {
      Fail(path, "bottom " + Num(z[0]) + " must be below top " + Num(z[1]));
      return false;
    }
    out = {z[0], z[1]};
    return true;
  }

  bool Value(const json& v, const std::string& path, std::vector<Eigen::Vector2d>& out) {
    if (!v.is_array()) {
      Fail(path, "expected an array of [x, y]");
      return false;
    }
    std::vector<Eigen::Vector2d> points(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!Value(v[i], Element(path, i), points[i])) return false;
    }
    out = std::move(points);
    return true;
  }

  bool Value(const json& v, const std::string& path, std::string& out) {
    if (!v.is_string()) {
      Fail(path, "expected a string");
      return false;
    }
    out = v.get<std::string>();
    return true;
  }

  bool Value(const json& v, const std::string& path, bool& out) {
    if (!v.is_boolean()) {
      Fail(path, "expected true or false");
      return false;
    }
    out = v.get<bool>();
    return true;
  }

  bool Value(const json& v, const std::string& path, Material& out) {
    if (!v.is_string()) {
      Fail(path, "expected a material (one of " + MaterialList() + ")");
      return false;
    }
    const std::string name = v.get<std::string>();
    for (const auto& [spelling, material] : kMaterials) {
      if (name == spelling) {
        out = material;
        return true;
      }
    }
    Fail(path, Quoted(name) + " is not a material (one of " + MaterialList() + ")");
    return false;
  }

  std::string source_;
  Status status_;
};

// Reads each element of the array node[key] with read(element_node, item) into `out`.
template <typename T, typename ReadOne>
void ReadList(Reader& r, const Node& node, std::string_view key, std::vector<T>& out,
              ReadOne read) {
  const json* v = node.Get(key);
  if (v == nullptr || !r.ok()) return;
  const std::string path = node.PathOf(key);
  if (!v->is_array()) return r.Fail(path, "expected an array");
  for (std::size_t i = 0; i < v->size() && r.ok(); ++i) {
    T item;
    read(Node{(*v)[i], Element(path, i)}, item);
    out.push_back(std::move(item));
  }
}

// Names that others refer to (doors by door_trials, goals by the rider) must be unique.
template <typename T>
void CheckUniqueNames(Reader& r, std::string_view list, const std::vector<T>& items,
                      std::string T::*name) {
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < items.size() && r.ok(); ++i) {
    const std::string& n = items[i].*name;
    auto [it, inserted] = seen.emplace(n, i);
    if (!inserted) {
      r.Fail(Member(Element(std::string(list), i), "name"),
             Quoted(n) + " is already the name of " + Element(std::string(list), it->second));
    }
  }
}

void ReadDefaults(Reader& r, const Node& n, WorldDefaults& d) {
  if (!r.Object(n, {"wall_height", "wall_thickness", "material"})) return;
  r.Positive(n, "wall_height", d.wall_height);
  r.Positive(n, "wall_thickness", d.wall_thickness);
  r.Field(n, "material", d.material);
}

void ReadWall(Reader& r, const Node& n, const WorldDefaults& d, Wall& w) {
  if (!r.Object(n, {"from", "to", "thickness", "z0", "height", "material"})) return;
  w.thickness = d.wall_thickness;
  w.height = d.wall_height;
  w.material = d.material;
  r.Field(n, "from", w.from, Need::kRequired);
  r.Field(n, "to", w.to, Need::kRequired);
  r.Positive(n, "thickness", w.thickness);
  r.Field(n, "z0", w.z0);
  r.Positive(n, "height", w.height);
  r.Field(n, "material", w.material);
  if (!r.ok()) return;
  if (w.from == w.to) return r.Fail(n.path, "from and to are the same point");
  if (!(w.z0 < w.height)) {
    r.Fail(n.path, "z0 " + Num(w.z0) + " must be below height " + Num(w.height));
  }
}

// The footprint [length, width] of a box: both > 0.
void ReadSize(Reader& r, const Node& n, Eigen::Vector2d& size) {
  if (!r.Field(n, "size", size, Need::kRequired)) return;
  if (!(size.x() > 0 && size.y() > 0)) {
    r.Fail(n.PathOf("size"),
           "length and width must be > 0, got [" + Num(size.x()) + ", " + Num(size.y()) + "]");
  }
}

void ReadBox(Reader& r, const Node& n, const WorldDefaults& d, Box& b) {
  if (!r.Object(n, {"center", "size", "z", "yaw", "material", "name"})) return;
  b.material = d.material;
  ZRange z;
  r.Field(n, "center", b.center, Need::kRequired);
  ReadSize(r, n, b.size);
  if (r.Field(n, "z", z, Need::kRequired)) {
    b.z_bottom = z.bottom;
    b.z_top = z.top;
  }
  r.Field(n, "yaw", b.yaw);
  r.Field(n, "material", b.material);
  r.Field(n, "name", b.name);
}

void ReadCylinder(Reader& r, const Node& n, const WorldDefaults& d, Cylinder& c) {
  if (!r.Object(n, {"center", "radius", "z", "material", "name"})) return;
  c.material = d.material;
  ZRange z;
  r.Field(n, "center", c.center, Need::kRequired);
  r.Positive(n, "radius", c.radius, Need::kRequired);
  if (r.Field(n, "z", z, Need::kRequired)) {
    c.z_bottom = z.bottom;
    c.z_top = z.top;
  }
  r.Field(n, "material", c.material);
  r.Field(n, "name", c.name);
}

// A leaf's defaults are DoorLeaf's (left hinge, 90 degrees into "+", 0.04 m, wood): a door is
// wooden whatever the walls are made of.
void ReadLeaf(Reader& r, const Node& n, DoorLeaf& leaf) {
  if (!r.Object(n, {"hinge", "open_deg", "side", "thickness", "material"})) return;
  if (auto hinge = r.Choice(n, "hinge", "left", "right")) {
    leaf.hinge = *hinge == 0 ? DoorLeaf::Hinge::kLeft : DoorLeaf::Hinge::kRight;
  }
  if (r.Field(n, "open_deg", leaf.open_deg) && !(leaf.open_deg >= 0 && leaf.open_deg <= 180)) {
    r.Fail(n.PathOf("open_deg"), Num(leaf.open_deg) + " is outside [0, 180]");
  }
  if (auto side = r.Choice(n, "side", "+", "-")) leaf.side = *side == 0 ? +1 : -1;
  r.Positive(n, "thickness", leaf.thickness);
  r.Field(n, "material", leaf.material);
}

void ReadJambs(Reader& r, const Node& n, DoorJambs& jambs) {
  if (!r.Object(n, {"depth", "width"})) return;
  r.Positive(n, "depth", jambs.depth);
  r.Positive(n, "width", jambs.width);
}

void ReadDoor(Reader& r, const Node& n, Door& door) {
  if (!r.Object(n, {"name", "left", "right", "header_height", "leaf", "jambs"})) return;
  r.Name(n, "name", door.name);
  r.Field(n, "left", door.left, Need::kRequired);
  r.Field(n, "right", door.right, Need::kRequired);
  if (r.ok() && !(door.width() > 0)) {
    return r.Fail(n.path, "left and right are the same point (the clear width must be > 0)");
  }
  r.Positive(n, "header_height", door.header_height);
  if (const json* leaf = n.Get("leaf"); leaf != nullptr && r.ok()) {
    ReadLeaf(r, Node{*leaf, n.PathOf("leaf")}, door.leaf.emplace());
  }
  if (const json* jambs = n.Get("jambs"); jambs != nullptr && r.ok()) {
    ReadJambs(r, Node{*jambs, n.PathOf("jambs")}, door.jambs.emplace());
  }
}

// Twice the signed area of a polygon (shoelace formula), m^2.
double TwiceArea(const std::vector<Eigen::Vector2d>& polygon) {
  double a = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& p = polygon[i];
    const Eigen::Vector2d& q = polygon[(i + 1) % polygon.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return a;
}

void ReadHole(Reader& r, const Node& n, FloorHole& hole) {
  if (!r.Object(n, {"polygon", "depth"})) return;
  if (r.Field(n, "polygon", hole.polygon, Need::kRequired)) {
    if (hole.polygon.size() < 3) {
      r.Fail(n.PathOf("polygon"),
             "expected at least 3 points, got " + std::to_string(hole.polygon.size()));
    } else if (TwiceArea(hole.polygon) == 0.0) {
      r.Fail(n.PathOf("polygon"), "encloses no area");
    }
  }
  r.Positive(n, "depth", hole.depth, Need::kRequired);
}

void ReadFloor(Reader& r, const Node& n, Floor& floor) {
  if (!r.Object(n, {"material", "holes"})) return;
  r.Field(n, "material", floor.material);
  ReadList(r, n, "holes", floor.holes, [&](const Node& e, FloorHole& h) { ReadHole(r, e, h); });
}

void ReadPerson(Reader& r, const Node& n, Person& p) {
  if (!r.Object(n, {"name", "radius", "height", "path", "speed", "loop", "start_s", "wait_s"})) {
    return;
  }
  r.Field(n, "name", p.name);
  r.Positive(n, "radius", p.radius);
  r.Positive(n, "height", p.height);
  if (r.Field(n, "path", p.path, Need::kRequired) && p.path.empty()) {
    r.Fail(n.PathOf("path"), "expected at least 1 point");
  }
  r.NonNegative(n, "speed", p.speed);
  r.Field(n, "loop", p.loop);
  r.Field(n, "start_s", p.start_s);
  r.NonNegative(n, "wait_s", p.wait_s);
}

void ReadNamedPose(Reader& r, const Node& n, NamedPose& p) {
  if (!r.Object(n, {"name", "pose"})) return;
  r.Name(n, "name", p.name);
  r.Field(n, "pose", p.pose, Need::kRequired);
}

void ReadDoorTrial(Reader& r, const Node& n, const World& world, DoorTrial& t) {
  if (!r.Object(n, {"door", "start"})) return;
  if (r.Field(n, "door", t.door, Need::kRequired) && world.FindDoor(t.door) == nullptr) {
    r.Fail(n.PathOf("door"), "no door named " + Quoted(t.door));
  }
  r.Field(n, "start", t.start, Need::kRequired);
}

// Checked before anything else: a newer format may well have keys this reader does not know.
void CheckFormat(Reader& r, const Node& top) {
  std::string format;
  const std::string expected = Quoted(std::string(kFormat));
  if (top.Get("format") == nullptr) return r.Fail("format", "missing (expected " + expected + ")");
  if (!r.Field(top, "format", format)) return;
  if (format != kFormat) {
    r.Fail("format", Quoted(format) + " is not supported (expected " + expected + ")");
  }
}

void ReadWorld(Reader& r, const json& doc, World& w) {
  if (!doc.is_object()) return r.Fail("", "expected a JSON object at the top level");
  const Node top{doc, ""};
  CheckFormat(r, top);
  r.Object(top, {"format", "name", "description", "defaults", "walls", "boxes", "cylinders",
                 "doors", "floor", "people", "starts", "goals", "door_trials"});
  r.Name(top, "name", w.name);
  r.Field(top, "description", w.description);
  // Defaults first, whatever the key order: the primitives take their values from them.
  if (const json* d = top.Get("defaults"); d != nullptr && r.ok()) {
    ReadDefaults(r, Node{*d, "defaults"}, w.defaults);
  }
  const WorldDefaults& d = w.defaults;
  ReadList(r, top, "walls", w.walls, [&](const Node& n, Wall& x) { ReadWall(r, n, d, x); });
  ReadList(r, top, "boxes", w.boxes, [&](const Node& n, Box& x) { ReadBox(r, n, d, x); });
  ReadList(r, top, "cylinders", w.cylinders,
           [&](const Node& n, Cylinder& x) { ReadCylinder(r, n, d, x); });
  ReadList(r, top, "doors", w.doors, [&](const Node& n, Door& x) { ReadDoor(r, n, x); });
  CheckUniqueNames(r, "doors", w.doors, &Door::name);
  w.floor.material = d.material;
  if (const json* f = top.Get("floor"); f != nullptr && r.ok()) {
    ReadFloor(r, Node{*f, "floor"}, w.floor);
  }
  ReadList(r, top, "people", w.people, [&](const Node& n, Person& x) { ReadPerson(r, n, x); });
  ReadList(r, top, "starts", w.starts,
           [&](const Node& n, NamedPose& x) { ReadNamedPose(r, n, x); });
  CheckUniqueNames(r, "starts", w.starts, &NamedPose::name);
  ReadList(r, top, "goals", w.goals, [&](const Node& n, NamedPose& x) { ReadNamedPose(r, n, x); });
  CheckUniqueNames(r, "goals", w.goals, &NamedPose::name);
  ReadList(r, top, "door_trials", w.door_trials,
           [&](const Node& n, DoorTrial& x) { ReadDoorTrial(r, n, w, x); });
}

// "line 3, column 9: syntax error ..." out of nlohmann's "[json.exception.parse_error.101] parse
// error at line 3, column 9: syntax error ...", so the message says it once, in our words.
std::string ParseErrorDetail(const std::string& what) {
  constexpr std::string_view kAt = "parse error at ";
  const auto at = what.find(kAt);
  if (at == std::string::npos) return what;
  const std::string rest = what.substr(at + kAt.size());
  const auto colon = rest.find(": ");
  if (colon == std::string::npos) return rest;
  return "(" + rest.substr(0, colon) + "): " + rest.substr(colon + 2);
}

// nlohmann reports a number too large for a double ("1e999") by its literal, not its place:
// "at byte 12: number overflow parsing '1e999'", with the byte found by looking the literal up.
std::string OverflowDetail(const std::string& what, const std::string& text) {
  const auto open = what.find('\'');
  const auto close = what.rfind('\'');
  const auto bracket = what.find("] ");
  const std::string detail = bracket == std::string::npos ? what : what.substr(bracket + 2);
  if (open == std::string::npos || close <= open) return ": " + detail;
  const auto at = text.find(what.substr(open + 1, close - open - 1));
  if (at == std::string::npos) return ": " + detail;
  return "at byte " + std::to_string(at + 1) + ": " + detail;
}

nav::Result<json> ParseJson(const std::string& text, const std::string& source) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    return Status::Error(kInvalidWorld, source + ": malformed JSON at byte " +
                                            std::to_string(e.byte) + " " +
                                            ParseErrorDetail(e.what()));
  } catch (const json::out_of_range& e) {
    return Status::Error(kInvalidWorld,
                         source + ": malformed JSON " + OverflowDetail(e.what(), text));
  }
}

}  // namespace

nav::Result<World> ParseWorld(const std::string& json_text, const std::string& source) {
  auto doc = ParseJson(json_text, source);
  if (!doc.ok()) return doc.status();
  Reader reader(source);
  World world;
  ReadWorld(reader, *doc, world);
  if (!reader.ok()) return reader.status();
  return world;
}

nav::Result<World> LoadWorldFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return Status::Error("world_not_found",
                         "cannot read world file '" + path + "': it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return Status::Error("world_not_found",
                         "cannot read world file '" + path + "': " + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return ParseWorld(text.str(), path);
}

}  // namespace autochair::hw::sim
