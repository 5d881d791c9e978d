#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "hw/sim/world.h"

namespace autochair::hw::sim {

// What a camera pixel or a contact hit; also the per-pixel ground-truth label of the camera.
enum class HitClass : std::uint8_t {
  kNothing = 0,   // no return within range
  kFloor = 1,     // the floor, including the lower floor of a hole
  kWall = 2,      // walls, door jambs and headers
  kDoorLeaf = 3,  // an open door leaf
  kBox = 4,
  kCylinder = 5,
  kPerson = 6,
  kHoleSide = 7,  // the vertical side of a floor hole (a step down's riser)
};

// An oriented box solid: every wall, box and door part becomes one.
struct SolidBox {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d half_size = Eigen::Vector2d::Zero();  // along its own x and y, m
  double yaw = 0.0;
  double z_bottom = 0.0;
  double z_top = 0.0;
  Material material = Material::kPaint;
  HitClass hit_class = HitClass::kBox;
  int surface_id = 0;  // stable index for procedural textures
  std::string name;    // what a contact reports ("wall 3", "bookshelf", "door A leaf")
};

struct SolidCylinder {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0.0;
  double z_bottom = 0.0;
  double z_top = 0.0;
  Material material = Material::kPaint;
  HitClass hit_class = HitClass::kCylinder;
  int surface_id = 0;
  std::string name;
};

// The static solids of a world: walls as boxes, door headers, jambs and leaves as boxes,
// boxes and cylinders as given, and the floor with its holes. People move, so they are added
// per time step by the simulator (as cylinders with HitClass::kPerson).
struct Scene {
  std::vector<SolidBox> boxes;
  std::vector<SolidCylinder> cylinders;
  Material floor_material = Material::kPaint;
  std::vector<FloorHole> holes;
};

Scene BuildScene(const World& world);

// The world's people at simulated time t (s) as solids (HitClass::kPerson, fabric).
std::vector<SolidCylinder> PeopleAt(const World& world, double t);

// The solids a door adds (header, jambs, leaf), named after the door.
std::vector<SolidBox> DoorSolids(const Door& door, const WorldDefaults& defaults,
                                 int first_surface_id);

}  // namespace autochair::hw::sim
