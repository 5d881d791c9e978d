#pragma once

namespace autochair::nav::perception {

// Standard deviation of the depth error along the optical axis of a Kinect-class camera, in
// metres, for a depth in metres: sigma(z) = 0.0012 + 0.0019 (z - 0.4)^2 (Nguyen, Izadi and
// Lovell, 2012). The segmentation scales its height tolerances with it so that a far, noisy
// floor is not cut into pieces while a near step of a few centimetres still is.
inline float AxialDepthSigma(float depth_m) {
  const float d = depth_m - 0.4f;
  return 0.0012f + 0.0019f * d * d;
}

}  // namespace autochair::nav::perception
