#include "hw/sim/camera/frame_shader.h"

namespace autochair::hw::sim {
FrameShader::FrameShader(const RayCaster& caster, std::span<const Primitive> dynamic)
    : caster_(caster),
      slots_((caster.primitives().size() + dynamic.size()) * kFacesPerPrimitive + 1, kUnknown),
      sides_(caster.primitives().size() + dynamic.size(), kUnknown) {}

FrameShader::Face FrameShader::MakeFace(const Primitive& p, int face) const {
  Face f;
  f.texture = MakeSurfaceTexture(p.material, p.surface_id, face);
  f.normal = FaceNormal(p, face, Eigen::Vector3d(p.cx, p.cy, p.z0));
  f.lit = Scaled(f.texture.base, FaceBrightness(f.normal));
  if (p.kind == Primitive::Kind::kCylinder) {  // a cap: uv = (x - cx, y - cy)
    f.ux = 1;
    f.u0 = -p.cx;
    f.vy = 1;
    f.v0 = -p.cy;
    return f;
  }
  // The box frame's coordinates, as RayCaster::Describe takes them: l.x along the box,
  // l.y across it, z up.
  const double c = p.cos_yaw;
  const double s = p.sin_yaw;
  const double lx0 = -(c * p.cx + s * p.cy);
  const double ly0 = s * p.cx - c * p.cy;
  if (face < 2) {  // uv = (l.y, z)
    f.ux = -s;
    f.uy = c;
    f.u0 = ly0;
    f.vz = 1;
  } else if (face < 4) {  // uv = (l.x, z)
    f.ux = c;
    f.uy = s;
    f.u0 = lx0;
    f.vz = 1;
  } else {  // uv = (l.x, l.y)
    f.ux = c;
    f.uy = s;
    f.u0 = lx0;
    f.vx = -s;
    f.vy = c;
    f.v0 = ly0;
  }
  return f;
}

FrameShader::Face FrameShader::MakeFloorFace() const {
  Face f;
  f.texture = MakeSurfaceTexture(caster_.floor_material(), kFloorSurfaceId, 0);
  f.lit = Scaled(f.texture.base, FaceBrightness(f.normal));
  f.ux = 1;
  f.vy = 1;
  return f;
}

int FrameShader::BuildFace(const RawHit& hit, int slot) {
  faces_.push_back(hit.primitive == nullptr ? MakeFloorFace() : MakeFace(*hit.primitive, hit.face));
  slots_[slot] = static_cast<int>(faces_.size()) - 1;
  return slots_[slot];
}

Color FrameShader::ShadeCylinderSide(const RawHit& hit, const Eigen::Vector3d& o,
                                     const Eigen::Vector3d& d) {
  const Primitive& p = *hit.primitive;
  int& side = sides_[p.index];
  if (side == kUnknown) {
    side_textures_.push_back(MakeSurfaceTexture(p.material, p.surface_id, kCylinderSide));
    side = static_cast<int>(side_textures_.size()) - 1;
  }
  const SurfaceTexture& t = side_textures_[side];
  // The same arithmetic as Describe and ShadeOpaque, so the colours are the same bytes.
  const Eigen::Vector3d point = o + hit.t * d;
  const Eigen::Vector3d normal = FaceNormal(p, kCylinderSide, point);
  const LocalOrigin l = ToLocal(p, point);
  Color c = Scaled(Scaled(t.base, FaceBrightness(normal)),
                   PatternFactor(t, PseudoAngle(l.x, l.y) * p.hx, l.z));
  if (p.material == Material::kMetal) {
    const float h = MetalHighlight(normal, d);
    c = {c.r + h, c.g + h, c.b + h};
  }
  return c;
}

Color FrameShader::ShadeGeneral(const RawHit& hit, const Eigen::Vector3d& o,
                                const Eigen::Vector3d& d) {
  return ShadeOpaque(caster_.Describe(hit, o, d), d, general_);
}

template <Material M>
void FrameShader::ShadeFaceRun(const Face& f, const RawHit* hits, const PixelRay* rays, int n,
                               const Eigen::Vector3d& o, float* rgb) {
  PatternCell cell;
  float pattern = 1.0f;
  bool have_cell = false;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& d = rays[i].d;
    // Shade's arithmetic, term for term, so the colours are the same bytes.
    const double t = hits[i].t;
    const double x = o.x() + t * d.x();
    const double y = o.y() + t * d.y();
    const double z = o.z() + t * d.z();
    if constexpr (kHasPattern<M>) {
      const PatternCell here = texture_detail::CellAt<M>(f.ux * x + f.uy * y + f.u0,
                                                         f.vx * x + f.vy * y + f.vz * z + f.v0);
      if (!have_cell || !(here == cell)) {
        cell = here;
        pattern = texture_detail::CellPattern<M>(f.texture, cell);
        have_cell = true;
      }
    }
    Color c = Scaled(f.lit, pattern);
    if constexpr (M == Material::kMetal) {
      const float h = MetalHighlight(f.normal, d);
      c = {c.r + h, c.g + h, c.b + h};
    }
    rgb[3 * i] = c.r;
    rgb[3 * i + 1] = c.g;
    rgb[3 * i + 2] = c.b;
  }
}

void FrameShader::ShadeRun(const RawHit* hits, const PixelRay* rays, int n,
                           const Eigen::Vector3d& o, float* rgb) {
  const int index = FaceIndex(hits[0]);
  if (index < 0) {  // curved or rare: pixel by pixel
    for (int i = 0; i < n; ++i) {
      const Color c = Shade(hits[i], o, rays[i].d);
      rgb[3 * i] = c.r;
      rgb[3 * i + 1] = c.g;
      rgb[3 * i + 2] = c.b;
    }
    return;
  }
  const Face& f = faces_[index];
  WithMaterial(f.texture.material,
               [&]<Material M>() { ShadeFaceRun<M>(f, hits, rays, n, o, rgb); });
}

}  // namespace autochair::hw::sim
