#include "hw/sim/camera/ray_caster.h"

#include <cmath>

namespace autochair::hw::sim {

RayCaster::RayCaster(const Scene& scene, double cell_size)
    : holes_(PrepareHoles(scene.holes)), floor_material_(scene.floor_material) {
  primitives_.reserve(scene.boxes.size() + scene.cylinders.size());
  for (const SolidBox& b : scene.boxes) primitives_.push_back(Primitive::FromBox(b));
  for (const SolidCylinder& c : scene.cylinders) {
    primitives_.push_back(Primitive::FromCylinder(c));
  }
  for (std::size_t i = 0; i < primitives_.size(); ++i) primitives_[i].index = static_cast<int>(i);
  grid_ = PrimitiveGrid(primitives_, cell_size);
}

RawHit RayCaster::Cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                       double t_max, std::span<const Primitive> dynamic) const {
  RawHit best;
  best.t = t_max;
  // The floor first: it bounds how far the grid walk has to go.
  CastFloor(holes_, o, d, t_min, &best);
  auto test = [&](const Primitive& p) {
    double t = 0;
    int face = 0;
    if (Intersect(p, o, d, t_min, best.t, &t, &face)) {
      best.t = t;
      best.primitive = &p;
      best.face = face;
      best.valid = true;
    }
  };
  for (const Primitive& p : dynamic) test(p);
  grid_.Walk(o, d, std::max(t_min, 0.0), best.t,
             [&](const int* begin, const int* end, double t_exit) {
               for (const int* it = begin; it != end; ++it) test(primitives_[*it]);
               // A hit inside this cell ends the walk; one that lies in a later cell does not yet,
               // because a primitive of the cells in between may still be nearer.
               return best.t > t_exit;
             });
  return best;
}

SurfacePoint RayCaster::Describe(const RawHit& hit, const Eigen::Vector3d& o,
                                 const Eigen::Vector3d& d) const {
  SurfacePoint s;
  s.point = o + hit.t * d;
  if (hit.primitive != nullptr) {
    const Primitive& p = *hit.primitive;
    s.hit_class = p.hit_class;
    s.material = p.material;
    s.surface_id = p.surface_id;
    s.face = hit.face;
    s.normal = FaceNormal(p, hit.face, s.point);
    const LocalOrigin l = ToLocal(p, s.point);
    if (p.kind == Primitive::Kind::kBox) {
      if (hit.face < 2) {
        s.uv = {l.y, l.z};
      } else if (hit.face < 4) {
        s.uv = {l.x, l.z};
      } else {
        s.uv = {l.x, l.y};
      }
    } else if (hit.face == kCylinderSide) {
      s.uv = {PseudoAngle(l.x, l.y) * p.hx, l.z};
    } else {
      s.uv = {l.x, l.y};
    }
    return s;
  }
  s.material = floor_material_;
  switch (hit.part) {
    case FloorHit::Part::kFloor:
      s.hit_class = HitClass::kFloor;
      s.surface_id = kFloorSurfaceId;
      s.uv = s.point.head<2>();
      break;
    case FloorHit::Part::kLowerFloor:
      s.hit_class = HitClass::kFloor;
      s.surface_id = LowerFloorSurfaceId(hit.hole);
      s.uv = s.point.head<2>();
      break;
    case FloorHit::Part::kHoleSide: {
      const PreparedHole& h = holes_[hit.hole];
      const Eigen::Vector2d& a = h.polygon[hit.face];
      s.hit_class = HitClass::kHoleSide;
      s.surface_id = HoleSideSurfaceId(hit.hole);
      s.face = hit.face;
      s.normal = HoleSideNormal(h, hit.face, d);
      s.uv = {(s.point.head<2>() - a).norm(), s.point.z()};
      break;
    }
  }
  return s;
}

}  // namespace autochair::hw::sim
