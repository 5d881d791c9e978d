#include "hw/sim/scene.h"

#include <cmath>

#include "nav/core/angle.h"

namespace autochair::hw::sim {
namespace {

SolidBox BoxAlong(const Eigen::Vector2d& center, const Eigen::Vector2d& dir, double length,
                  double width, double z0, double z1, Material m, HitClass c, int id,
                  std::string name) {
  SolidBox b;
  b.center = center;
  b.half_size = Eigen::Vector2d(length / 2, width / 2);
  b.yaw = std::atan2(dir.y(), dir.x());
  b.z_bottom = z0;
  b.z_top = z1;
  b.material = m;
  b.hit_class = c;
  b.surface_id = id;
  b.name = std::move(name);
  return b;
}

}  // namespace

std::vector<SolidBox> DoorSolids(const Door& door, const WorldDefaults& defaults,
                                 int first_surface_id) {
  std::vector<SolidBox> out;
  int id = first_surface_id;
  const Eigen::Vector2d u = door.along();
  const Eigen::Vector2d n = door.normal();
  const double w = door.width();
  const double top = defaults.wall_height;

  if (door.header_height < top) {
    double span = w;
    if (door.jambs) span += 2 * door.jambs->width;
    out.push_back(BoxAlong(door.center(), u, span, defaults.wall_thickness, door.header_height, top,
                           defaults.material, HitClass::kWall, id++,
                           "door " + door.name + " header"));
  }
  if (door.jambs) {
    const double jw = door.jambs->width;
    out.push_back(BoxAlong(door.left - u * (jw / 2), u, jw, door.jambs->depth, 0.0, top,
                           defaults.material, HitClass::kWall, id++,
                           "door " + door.name + " left jamb"));
    out.push_back(BoxAlong(door.right + u * (jw / 2), u, jw, door.jambs->depth, 0.0, top,
                           defaults.material, HitClass::kWall, id++,
                           "door " + door.name + " right jamb"));
  }
  if (door.leaf) {
    const DoorLeaf& leaf = *door.leaf;
    const double th = nav::DegToRad(leaf.open_deg);
    const double s = leaf.side;
    // d: from the hinge along the leaf; e: across the leaf, away from the opening, so the
    // leaf's inner face stays on the hinge edge's line and the clear width is unchanged.
    Eigen::Vector2d hinge, d, e;
    if (leaf.hinge == DoorLeaf::Hinge::kLeft) {
      hinge = door.left;
      d = std::cos(th) * u + s * std::sin(th) * n;
      e = -std::sin(th) * u + s * std::cos(th) * n;
    } else {
      hinge = door.right;
      d = -std::cos(th) * u + s * std::sin(th) * n;
      e = std::sin(th) * u + s * std::cos(th) * n;
    }
    const Eigen::Vector2d center = hinge + d * (w / 2) + e * (leaf.thickness / 2);
    // 1 cm under the leaf, as in real doors: the floor is seen under it at grazing angles.
    out.push_back(BoxAlong(center, d, w, leaf.thickness, 0.01, door.header_height, leaf.material,
                           HitClass::kDoorLeaf, id++, "door " + door.name + " leaf"));
  }
  return out;
}

Scene BuildScene(const World& world) {
  Scene scene;
  int id = 0;
  for (std::size_t i = 0; i < world.walls.size(); ++i) {
    const Wall& w = world.walls[i];
    const Eigen::Vector2d dir = w.to - w.from;
    const double len = dir.norm();
    if (len <= 0) continue;
    scene.boxes.push_back(BoxAlong(0.5 * (w.from + w.to), dir / len, len, w.thickness, w.z0,
                                   w.height, w.material, HitClass::kWall, id++,
                                   "wall " + std::to_string(i)));
  }
  for (std::size_t i = 0; i < world.boxes.size(); ++i) {
    const Box& b = world.boxes[i];
    SolidBox s;
    s.center = b.center;
    s.half_size = b.size / 2;
    s.yaw = b.yaw;
    s.z_bottom = b.z_bottom;
    s.z_top = b.z_top;
    s.material = b.material;
    s.hit_class = HitClass::kBox;
    s.surface_id = id++;
    s.name = b.name.empty() ? "box " + std::to_string(i) : b.name;
    scene.boxes.push_back(std::move(s));
  }
  for (const Door& d : world.doors) {
    for (SolidBox& b : DoorSolids(d, world.defaults, id)) {
      id = b.surface_id + 1;
      scene.boxes.push_back(std::move(b));
    }
  }
  for (std::size_t i = 0; i < world.cylinders.size(); ++i) {
    const Cylinder& c = world.cylinders[i];
    SolidCylinder s;
    s.center = c.center;
    s.radius = c.radius;
    s.z_bottom = c.z_bottom;
    s.z_top = c.z_top;
    s.material = c.material;
    s.hit_class = HitClass::kCylinder;
    s.surface_id = id++;
    s.name = c.name.empty() ? "cylinder " + std::to_string(i) : c.name;
    scene.cylinders.push_back(std::move(s));
  }
  scene.floor_material = world.floor.material;
  scene.holes = world.floor.holes;
  return scene;
}

std::vector<SolidCylinder> PeopleAt(const World& world, double t) {
  std::vector<SolidCylinder> people;
  people.reserve(world.people.size());
  for (const Person& p : world.people) {
    SolidCylinder c;
    c.center = PersonPosition(p, t);
    c.radius = p.radius;
    c.z_bottom = 0.0;
    c.z_top = p.height;
    c.material = Material::kFabric;
    c.hit_class = HitClass::kPerson;
    c.surface_id = 100000 + static_cast<int>(people.size());  // clear of the static surfaces
    c.name = p.name;
    people.push_back(std::move(c));
  }
  return people;
}

}  // namespace autochair::hw::sim
