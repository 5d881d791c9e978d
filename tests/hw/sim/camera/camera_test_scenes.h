#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

#include "hw/sim/camera/depth_camera.h"
#include "hw/sim/scene.h"

namespace autochair::hw::sim::testing {

// Scene builders and helpers for the camera tests: analytic worlds built from solids.

// A wall from `from` to `to` (segment at its centre line).
inline SolidBox WallSolid(Eigen::Vector2d from, Eigen::Vector2d to, int id,
                          Material material = Material::kPaint, double thickness = 0.12,
                          double height = 2.4, HitClass hit_class = HitClass::kWall) {
  SolidBox b;
  const Eigen::Vector2d dir = to - from;
  b.center = 0.5 * (from + to);
  b.half_size = Eigen::Vector2d(dir.norm() / 2, thickness / 2);
  b.yaw = std::atan2(dir.y(), dir.x());
  b.z_bottom = 0;
  b.z_top = height;
  b.material = material;
  b.hit_class = hit_class;
  b.surface_id = id;
  b.name = "wall " + std::to_string(id);
  return b;
}

inline SolidBox BoxSolid(Eigen::Vector2d center, Eigen::Vector2d size, double z0, double z1, int id,
                         Material material = Material::kPaint, double yaw = 0) {
  SolidBox b;
  b.center = center;
  b.half_size = size / 2;
  b.yaw = yaw;
  b.z_bottom = z0;
  b.z_top = z1;
  b.material = material;
  b.hit_class = HitClass::kBox;
  b.surface_id = id;
  b.name = "box " + std::to_string(id);
  return b;
}

inline SolidCylinder CylinderSolid(Eigen::Vector2d center, double radius, double z0, double z1,
                                   int id, Material material = Material::kPaint,
                                   HitClass hit_class = HitClass::kCylinder) {
  SolidCylinder c;
  c.center = center;
  c.radius = radius;
  c.z_bottom = z0;
  c.z_top = z1;
  c.material = material;
  c.hit_class = hit_class;
  c.surface_id = id;
  c.name = "cylinder " + std::to_string(id);
  return c;
}

// A wall facing the chair at the origin (yaw 0): its near face is the plane x = face_x, wide
// and tall enough to fill the view of a level camera at any distance used in the tests.
inline SolidBox FacingWall(double face_x, int id, Material material = Material::kPaint) {
  return WallSolid({face_x + 0.06, -20}, {face_x + 0.06, 20}, id, material, 0.12, 6.0);
}

// Camera options: level (no pitch), every effect as asked.
inline DepthCameraOptions LevelCamera(bool noise = true, bool flying = true, bool effects = true) {
  DepthCameraOptions o;
  o.mount.pitch_deg = 0;
  o.noise = noise;
  o.flying_pixels = flying;
  o.material_effects = effects;
  return o;
}

// The world point of pixel (u, v) at optical depth z.
inline Eigen::Vector3d BackProject(const DepthCamera& camera, const nav::Pose2& world_T_base, int u,
                                   int v, double z) {
  const nav::CameraIntrinsics& k = camera.options().intrinsics;
  const Eigen::Vector3d p((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z);
  return camera.WorldTCamera(world_T_base) * p;
}

// The pixel a world point projects to (rounded), and its optical depth.
struct Projection {
  int u = 0;
  int v = 0;
  double z = 0;
};
inline Projection Project(const DepthCamera& camera, const nav::Pose2& world_T_base,
                          const Eigen::Vector3d& world_point) {
  const nav::CameraIntrinsics& k = camera.options().intrinsics;
  const Eigen::Vector3d p = camera.WorldTCamera(world_T_base).inverse() * world_point;
  return {static_cast<int>(std::lround(k.fx * p.x() / p.z() + k.cx)),
          static_cast<int>(std::lround(k.fy * p.y() / p.z() + k.cy)), p.z()};
}

inline std::size_t PixelIndex(const SimCameraFrame& f, int u, int v) {
  return static_cast<std::size_t>(v) * f.frame.intrinsics.width + u;
}

// An office floor of about 20 x 14 m: outer and inner walls with doors (headers, jambs,
// leaves), desks with four legs, shelves, cabinets, chairs, a glass partition, posts. About
// 250 primitives, the size the camera's time budget is specified for.
inline Scene OfficeScene() {
  Scene s;
  int id = 0;
  auto wall = [&](Eigen::Vector2d a, Eigen::Vector2d b, Material m = Material::kPaint) {
    s.boxes.push_back(WallSolid(a, b, id++, m));
  };
  // Outer walls.
  wall({0, 0}, {20, 0});
  wall({20, 0}, {20, 14});
  wall({20, 14}, {0, 14});
  wall({0, 14}, {0, 0});
  // A corridor along y = 6..8 with rooms on both sides; doors 0.9 m wide every 4 m.
  WorldDefaults defaults;
  for (int side = 0; side < 2; ++side) {
    const double y = side == 0 ? 6.0 : 8.0;
    double x = 0;
    for (int room = 0; room < 5; ++room) {
      const double door_left = room * 4.0 + 1.5;
      const double door_right = door_left + 0.9;
      wall({x, y}, {door_left - 0.04, y});
      x = door_right + 0.04;
      Door door;
      door.name = std::to_string(side) + "-" + std::to_string(room);
      door.left = {door_left, y};
      door.right = {door_right, y};
      door.jambs = DoorJambs{};
      DoorLeaf leaf;
      leaf.open_deg = 30.0 + 15.0 * room;
      leaf.side = side == 0 ? -1 : +1;  // into the rooms
      door.leaf = leaf;
      for (SolidBox& b : DoorSolids(door, defaults, id)) {
        id = b.surface_id + 1;
        s.boxes.push_back(std::move(b));
      }
    }
    wall({x, y}, {20, y});
  }
  // Room dividers, one of them glass.
  for (int room = 1; room < 5; ++room) {
    const Material m = room == 2 ? Material::kGlass : Material::kPaint;
    wall({room * 4.0, 0}, {room * 4.0, 6}, m);
    wall({room * 4.0, 8}, {room * 4.0, 14});
  }
  // Furniture in every room: a desk (top + 4 legs), a shelf, a cabinet, two chairs.
  const Material shelf_materials[] = {Material::kWood, Material::kPlain, Material::kBlack,
                                      Material::kWood, Material::kFabric};
  for (int side = 0; side < 2; ++side) {
    for (int room = 0; room < 5; ++room) {
      const double x0 = room * 4.0;
      const double y0 = side == 0 ? 0.0 : 8.0;
      const Eigen::Vector2d desk(x0 + 2.0, y0 + 3.0);
      s.boxes.push_back(BoxSolid(desk, {1.4, 0.7}, 0.70, 0.74, id++, Material::kWood, 0.1 * room));
      for (int leg = 0; leg < 4; ++leg) {
        const double c = std::cos(0.1 * room);
        const double sn = std::sin(0.1 * room);
        const double lx = (leg & 1 ? 0.65 : -0.65);
        const double ly = (leg & 2 ? 0.3 : -0.3);
        s.cylinders.push_back(
            CylinderSolid(desk + Eigen::Vector2d(c * lx - sn * ly, sn * lx + c * ly), 0.025, 0,
                          0.70, id++, Material::kMetal));
      }
      s.boxes.push_back(
          BoxSolid({x0 + 0.3, y0 + 3.0}, {0.4, 1.6}, 0, 1.9, id++, shelf_materials[room]));
      s.boxes.push_back(
          BoxSolid({x0 + 3.5, y0 + 1.0}, {0.5, 0.6}, 0, 1.2, id++, Material::kMetal, 0.3));
      for (int chair = 0; chair < 2; ++chair) {
        s.cylinders.push_back(CylinderSolid({x0 + 1.6 + 0.8 * chair, y0 + 3.9}, 0.25, 0.0, 0.9,
                                            id++, Material::kFabric));
      }
      s.boxes.push_back(BoxSolid({x0 + 1.0, y0 + 5.2}, {1.8, 0.5}, 0, 0.45, id++, Material::kFabric,
                                 0.05 * room));
    }
  }
  // Posts along the corridor.
  for (int i = 0; i < 8; ++i) {
    s.cylinders.push_back(CylinderSolid({2.5 + 2.2 * i, 7.0 + (i % 2 ? 0.6 : -0.6)}, 0.1, 0, 2.4,
                                        id++, Material::kPaint));
  }
  s.floor_material = Material::kPaint;
  s.holes.push_back({{{17.5, 6.3}, {19.5, 6.3}, {19.5, 7.7}, {17.5, 7.7}}, 0.18});
  return s;
}

}  // namespace autochair::hw::sim::testing
