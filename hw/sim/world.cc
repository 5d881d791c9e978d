#include "hw/sim/world.h"

#include <cmath>

namespace autochair::hw::sim {

const Door* World::FindDoor(const std::string& door_name) const {
  for (const Door& d : doors) {
    if (d.name == door_name) return &d;
  }
  return nullptr;
}

namespace {

// Position after walking `s` metres along a polyline given as vertices.
Eigen::Vector2d AlongPolyline(const std::vector<Eigen::Vector2d>& pts, double s) {
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const double len = (pts[i + 1] - pts[i]).norm();
    if (s <= len) return len > 0 ? pts[i] + (pts[i + 1] - pts[i]) * (s / len) : pts[i];
    s -= len;
  }
  return pts.back();
}

}  // namespace

Eigen::Vector2d PersonPosition(const Person& person, double t) {
  const auto& path = person.path;
  if (path.empty()) return Eigen::Vector2d::Zero();
  if (path.size() == 1 || t <= person.start_s || person.speed <= 0) return path.front();

  // One cycle: the legs of the route, each followed by a pause at the vertex it reaches.
  // loop: 0→1→…→n-1→0; back and forth: 0→…→n-1→…→0.
  std::vector<Eigen::Vector2d> route = path;
  if (person.loop) {
    route.push_back(path.front());
  } else {
    for (std::size_t i = path.size() - 1; i-- > 0;) route.push_back(path[i]);
  }
  const std::size_t legs = route.size() - 1;
  double cycle = 0.0;
  for (std::size_t i = 0; i < legs; ++i) {
    cycle += (route[i + 1] - route[i]).norm() / person.speed + person.wait_s;
  }
  if (cycle <= 0.0) return path.front();
  double tc = std::fmod(t - person.start_s, cycle);
  for (std::size_t i = 0; i < legs; ++i) {
    const double leg_s = (route[i + 1] - route[i]).norm() / person.speed;
    if (tc < leg_s) {
      return AlongPolyline({route[i], route[i + 1]}, tc * person.speed);
    }
    tc -= leg_s;
    if (tc < person.wait_s) return route[i + 1];
    tc -= person.wait_s;
  }
  return route.back();
}

}  // namespace autochair::hw::sim
