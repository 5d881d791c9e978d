#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "hw/sim/camera/ray_caster.h"
#include "hw/sim/camera/surface_texture.h"
#include "hw/sim/camera/view_bins.h"

namespace autochair::hw::sim {

// Colour for one frame. Every flat face in view gets its shading constants once (the lit base
// colour, its texture keys, the affine map from a world point to its surface coordinates), so
// a pixel costs one point, two dot products and its texture pattern. Curved cylinder sides keep
// only their texture per frame (the normal and coordinates vary per pixel), and the rare hole
// parts take the general path (RayCaster::Describe + ShadeOpaque); both give the same colours
// as the general path.
class FrameShader {
 public:
  // `dynamic`: the frame's moving primitives, numbered (Primitive::index) after the static.
  FrameShader(const RayCaster& caster, std::span<const Primitive> dynamic);

  // The colour of an opaque hit of the ray o + t d. Inline: it runs for every pixel.
  Color Shade(const RawHit& hit, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
    const int index = FaceIndex(hit);
    if (index == kGeneral) return ShadeGeneral(hit, o, d);
    if (index == kSide) return ShadeCylinderSide(hit, o, d);
    const Face& f = faces_[index];
    const double x = o.x() + hit.t * d.x();
    const double y = o.y() + hit.t * d.y();
    const double z = o.z() + hit.t * d.z();
    Color c = Scaled(f.lit, PatternFactor(f.texture, f.ux * x + f.uy * y + f.u0,
                                          f.vx * x + f.vy * y + f.vz * z + f.v0));
    if (f.texture.material == Material::kMetal) {
      const float h = MetalHighlight(f.normal, d);
      c = {c.r + h, c.g + h, c.b + h};
    }
    return c;
  }

  // Optional structure-of-arrays copies of a run's hits[i].t and rays[i].d (x, y, z), each
  // starting at the run's first pixel, for the wide loops to load four or eight at once.
  struct RunColumns {
    const double* t = nullptr;
    const double* d[3] = {nullptr, nullptr, nullptr};
  };

  // The colours of n neighbouring hits on one surface (the primitive, face and floor part of
  // hits[0]) along rays[0..n) from o, as 3 n floats r g b: Shade's colours, with the face
  // looked up and the material's pattern chosen once per run, and each texture cell's value
  // computed once while consecutive pixels stay in it. `columns`, when given, must hold the
  // same values as hits and rays (same bytes either way).
  void ShadeRun(const RawHit* hits, const PixelRay* rays, int n, const Eigen::Vector3d& o,
                float* rgb, const RunColumns* columns = nullptr);

 private:
  struct Face {
    double ux = 0, uy = 0, u0 = 0;          // u = ux x + uy y + u0
    double vx = 0, vy = 0, vz = 0, v0 = 0;  // v = vx x + vy y + vz z + v0
    Color lit;                              // base colour times the face's brightness
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    SurfaceTexture texture;
  };
  static constexpr int kFacesPerPrimitive = 6;
  static constexpr int kUnknown = -1;
  static constexpr int kGeneral = -2;
  static constexpr int kSide = -3;  // a cylinder's side

  // Index into faces_, or kGeneral, or kSide.
  int FaceIndex(const RawHit& hit) {
    int slot = static_cast<int>(slots_.size()) - 1;  // the floor's
    if (hit.primitive == nullptr) {
      if (hit.part != FloorHit::Part::kFloor) return kGeneral;
    } else {
      const Primitive& p = *hit.primitive;
      slot = p.index * kFacesPerPrimitive + hit.face;
      if (p.index < 0 || slot >= static_cast<int>(slots_.size()) - 1) return kGeneral;
      if (p.kind == Primitive::Kind::kCylinder && hit.face == kCylinderSide) return kSide;
    }
    const int index = slots_[slot];
    return index != kUnknown ? index : BuildFace(hit, slot);
  }
  int BuildFace(const RawHit& hit, int slot);
  template <Material M>
  static void ShadeFaceRun(const Face& f, const RawHit* hits, const PixelRay* rays, int n,
                           const Eigen::Vector3d& o, float* rgb, const RunColumns* columns);
  Color ShadeGeneral(const RawHit& hit, const Eigen::Vector3d& o, const Eigen::Vector3d& d);
  // RayCaster::Describe + ShadeOpaque for a cylinder side, with the texture kept per frame.
  Color ShadeCylinderSide(const RawHit& hit, const Eigen::Vector3d& o, const Eigen::Vector3d& d);
  // The texture of primitive p's cylinder side, made on first use.
  const SurfaceTexture& SideTexture(const Primitive& p);
  // ShadeCylinderSide's colour with the material known: M == p.material.
  template <Material M>
  static Color ShadeSideAs(const Primitive& p, const SurfaceTexture& t, double hit_t,
                           const Eigen::Vector3d& o, const Eigen::Vector3d& d);
  Face MakeFace(const Primitive& p, int face) const;
  Face MakeFloorFace() const;

  const RayCaster& caster_;
  std::vector<int> slots_;  // per (primitive, face), then the floor: an index, or the above
  std::vector<Face> faces_;
  std::vector<int> sides_;  // per primitive: index into side_textures_, or kUnknown
  std::vector<SurfaceTexture> side_textures_;
  TextureCache general_;
};

}  // namespace autochair::hw::sim
