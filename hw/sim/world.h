#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "nav/core/pose2.h"

namespace autochair::hw::sim {

// A simulated world as ../shared/specs/world-format.md defines it (format autochair-world/1).
// Plain data: world_loader.h reads it from JSON, scene.h turns it into solids.

enum class Material { kPaint, kWood, kFabric, kMetal, kGlass, kBlack, kPlain };

struct WorldDefaults {
  double wall_height = 2.4;      // m
  double wall_thickness = 0.12;  // m
  Material material = Material::kPaint;
};

struct Wall {
  Eigen::Vector2d from = Eigen::Vector2d::Zero();
  Eigen::Vector2d to = Eigen::Vector2d::Zero();
  double thickness = 0.12;  // m, centred on the segment
  double z0 = 0.0;          // bottom, m
  double height = 2.4;      // top, m
  Material material = Material::kPaint;
};

struct Box {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  // footprint centre, m
  Eigen::Vector2d size = Eigen::Vector2d::Zero();    // [length, width] along its own axes, m
  double z_bottom = 0.0;                             // m
  double z_top = 0.0;                                // m
  double yaw = 0.0;                                  // rad
  Material material = Material::kPaint;
  std::string name;
};

struct Cylinder {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0.0;
  double z_bottom = 0.0;
  double z_top = 0.0;
  Material material = Material::kPaint;
  std::string name;
};

struct DoorLeaf {
  enum class Hinge { kLeft, kRight };
  Hinge hinge = Hinge::kLeft;
  double open_deg = 90.0;   // 0 closes the opening, 90 stands perpendicular to the wall
  int side = +1;            // +1: swung into side "+" (along the door normal), -1: side "-"
  double thickness = 0.04;  // m
  Material material = Material::kWood;
};

struct DoorJambs {
  double depth = 0.14;  // across the wall, m
  double width = 0.04;  // along the wall, m
};

struct Door {
  std::string name;
  Eigen::Vector2d left = Eigen::Vector2d::Zero();  // clear opening edges at floor level
  Eigen::Vector2d right = Eigen::Vector2d::Zero();
  double header_height = 2.03;  // m
  std::optional<DoorLeaf> leaf;
  std::optional<DoorJambs> jambs;

  double width() const { return (right - left).norm(); }
  Eigen::Vector2d center() const { return 0.5 * (left + right); }
  // Unit vector from left to right.
  Eigen::Vector2d along() const { return (right - left).normalized(); }
  // Unit normal: along() rotated by +90 degrees; side "+" is where it points.
  Eigen::Vector2d normal() const {
    const Eigen::Vector2d a = along();
    return {-a.y(), a.x()};
  }
};

struct FloorHole {
  std::vector<Eigen::Vector2d> polygon;  // m
  double depth = 0.0;                    // drop below the floor, m (positive)
};

struct Floor {
  Material material = Material::kPaint;
  std::vector<FloorHole> holes;
};

struct Person {
  std::string name;
  double radius = 0.25;  // m
  double height = 1.75;  // m
  std::vector<Eigen::Vector2d> path;
  double speed = 1.0;    // m/s
  bool loop = false;     // true: round the path; false: back and forth
  double start_s = 0.0;  // starts walking at this simulated time, s
  double wait_s = 0.0;   // pause at each vertex, s
};

struct NamedPose {
  std::string name;
  nav::Pose2 pose;  // of the chair's base frame
};

struct DoorTrial {
  std::string door;
  nav::Pose2 start;
};

struct World {
  std::string name;
  std::string description;
  WorldDefaults defaults;
  std::vector<Wall> walls;
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  std::vector<Door> doors;
  Floor floor;
  std::vector<Person> people;
  std::vector<NamedPose> starts;
  std::vector<NamedPose> goals;
  std::vector<DoorTrial> door_trials;

  const Door* FindDoor(const std::string& door_name) const;
};

// Where a person stands at simulated time t (s): at path[0] before start_s, then walking the
// path at `speed`, pausing wait_s at each vertex, round (loop) or back and forth.
Eigen::Vector2d PersonPosition(const Person& person, double t);

}  // namespace autochair::hw::sim
