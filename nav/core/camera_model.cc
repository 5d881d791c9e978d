#include "nav/core/camera_model.h"

#include "nav/core/angle.h"

namespace autochair::nav {

Eigen::Isometry3d CameraMount::base_T_camera() const {
  // Optical axes in base for a level camera looking forward: x_opt = -y, y_opt = -z, z_opt = x.
  Eigen::Matrix3d level;
  level << 0, 0, 1,  //
      -1, 0, 0,      //
      0, -1, 0;
  // A positive rotation about base y tilts the view axis (+x) downward.
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(DegToRad(yaw_deg), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(DegToRad(pitch_deg), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(DegToRad(roll_deg), Eigen::Vector3d::UnitX()))
                                .toRotationMatrix() *
                            level;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

}  // namespace autochair::nav
