#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "nav/core/camera_model.h"
#include "nav/core/options.h"
#include "nav/core/rgbd_frame.h"
#include "nav/core/status.h"

// Camera-mount calibration (issue 12): the camera's height, pitch and roll from the floor plane,
// and its yaw from a wall the chair faces squarely, measured on depth frames of a chair standing
// still. The angles follow CameraMount (nav/core/camera_model.h): base_T_camera = Rz(yaw)
// Ry(pitch) Rx(roll) times the level optical frame, pitch positive looking down, roll positive
// rolled to the camera's right, yaw positive turned left. The mount's x and y cannot be seen from
// a floor and a wall; they are kept from the nominal mount.
namespace autochair::nav::perception {

struct MountCalibrationOptions {
  int decimation = 2;                // pixel count divided by 1, 2 or 4 (as PerceptionOptions)
  double min_range = 0.5;            // nearest depth used, m
  double max_range = 4.0;            // farthest depth used, m: far floor is noisy (2.6 cm at 4 m)
  double below_camera = 0.2;         // floor candidates lie this far below the camera, nominally, m
  double floor_max_tilt_deg = 20.0;  // the floor's normal may be this far from the nominal up
  double max_height_error = 0.5;     // the floor lies within this of the nominal height, m
  int min_floor_points = 1000;       // floor inliers a frame needs
  double ransac_distance = 0.03;     // RANSAC plane inlier band, m
  int ransac_iterations = 300;       // RANSAC iteration cap
  int ransac_max_points = 20000;     // RANSAC runs on at most this many points (evenly sampled)
  double inlier_sigmas = 3.0;  // refinement keeps points within this many noise sigmas of the plane
  double min_inlier_band = 0.01;    // ... and never a narrower band than this, m
  bool estimate_yaw = true;         // look for a wall faced squarely
  double wall_min_height = 0.15;    // wall candidates lie this far above the fitted floor, m
  double wall_max_tilt_deg = 10.0;  // the wall's normal may be this far from horizontal
  double wall_max_yaw_deg = 30.0;   // the wall's normal may be this far from the nominal view
  int min_wall_points = 1000;       // wall inliers a frame needs for a yaw
  double min_frame_fraction = 0.5;  // the floor (the wall) must be found in this share of frames
  double agreement_height = 0.02;   // frames further than this from the median height are out, m
  double agreement_deg = 1.0;       // ... and further than this from the median angles, degrees
  int seed = 1;                     // RANSAC sampling seed: same frames, same answer

  template <class V>
  void VisitFields(V& v) {
    v.OneOf("decimation", decimation,
            "divide the pixel count by this: 1 = every pixel, 2 = every other row, 4 = every "
            "other row and column",
            {1, 2, 4});
    v.Field("min_range", min_range, "nearest depth used, m", Range{0.1, 10});
    v.Field("max_range", max_range, "farthest depth used, m", Range{0.2, 20});
    v.Field("below_camera", below_camera,
            "floor candidates lie this far below the camera (nominal mount), m", Range{0, 2});
    v.Field("floor_max_tilt_deg", floor_max_tilt_deg,
            "floor normal at most this far from the nominal up, degrees", Range{1, 45});
    v.Field("max_height_error", max_height_error,
            "floor at most this far from the nominal camera height, m", Range{0.01, 2});
    v.Field("min_floor_points", min_floor_points, "floor inliers a frame needs", Range{50, 1e7});
    v.Field("ransac_distance", ransac_distance, "RANSAC plane inlier band, m", Range{0.002, 0.2});
    v.Field("ransac_iterations", ransac_iterations, "RANSAC iteration cap", Range{10, 100000});
    v.Field("ransac_max_points", ransac_max_points, "RANSAC sample cloud size cap",
            Range{100, 1e7});
    v.Field("inlier_sigmas", inlier_sigmas,
            "refinement keeps points within this many depth-noise sigmas of the plane",
            Range{1, 10});
    v.Field("min_inlier_band", min_inlier_band, "narrowest refinement band, m", Range{0.001, 0.2});
    v.Field("estimate_yaw", estimate_yaw, "estimate the yaw from a wall faced squarely");
    v.Field("wall_min_height", wall_min_height,
            "wall candidates lie this far above the fitted floor, m", Range{0, 2});
    v.Field("wall_max_tilt_deg", wall_max_tilt_deg,
            "wall normal at most this far from horizontal, degrees", Range{1, 45});
    v.Field("wall_max_yaw_deg", wall_max_yaw_deg,
            "wall normal at most this far from the nominal view direction, degrees", Range{1, 60});
    v.Field("min_wall_points", min_wall_points, "wall inliers a frame needs for a yaw",
            Range{50, 1e7});
    v.Field("min_frame_fraction", min_frame_fraction,
            "share of the frames in which the floor (the wall) must be found", Range{0.01, 1});
    v.Field("agreement_height", agreement_height,
            "frames further than this from the median height are set aside, m", Range{0.001, 1});
    v.Field("agreement_deg", agreement_deg,
            "frames further than this from the median pitch, roll or yaw are set aside, degrees",
            Range{0.01, 30});
    v.Field("seed", seed, "RANSAC seed", Range{0, 2147483647});
  }
  Status Validate() const {
    if (decimation != 1 && decimation != 2 && decimation != 4) {
      return Status::Error("invalid_config", "decimation must be 1, 2 or 4");
    }
    if (min_range >= max_range) return Status::Error("invalid_config", "min_range >= max_range");
    return Status::Ok();
  }
};

// A plane n . p + d = 0 in the camera's optical frame (x right, y down, z forward), n unit and
// pointing to the camera's side, so d > 0 is the camera's distance to it.
struct PlaneFit {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  double offset = 0.0;        // m
  int inliers = 0;            // points of the final least-squares fit
  double rms_residual = 0.0;  // of those points, m
};

// One frame's estimate.
struct FrameMountEstimate {
  std::uint64_t sequence = 0;  // the frame's
  PlaneFit floor;
  double height = 0.0;     // camera above the floor, m
  double pitch_deg = 0.0;  // degrees
  double roll_deg = 0.0;   // degrees
  // 1-sigma errors of this frame's values from the fit (residuals, inlier count and spread).
  double height_fit_sigma = 0.0;  // m
  double pitch_fit_sigma_deg = 0.0;
  double roll_fit_sigma_deg = 0.0;
  bool has_yaw = false;
  PlaneFit wall;  // when has_yaw
  double yaw_deg = 0.0;
  double yaw_fit_sigma_deg = 0.0;
  std::string yaw_problem;  // why there is no yaw, when !has_yaw
};

// One estimated quantity over all frames.
struct MountValue {
  double value = 0.0;  // mean over the frames that gave one
  // 1-sigma uncertainty of `value`: the larger of the spread over the frames and the fits'
  // own errors, each divided by sqrt(frames).
  double sigma = 0.0;
  double spread = 0.0;     // standard deviation over the frames (0 for one frame)
  double fit_sigma = 0.0;  // mean of the frames' fit errors
  int frames = 0;          // frames that gave a value
};

struct MountCalibration {
  MountValue height;     // m
  MountValue pitch_deg;  // degrees
  MountValue roll_deg;   // degrees
  bool has_yaw = false;
  MountValue yaw_deg;       // degrees, when has_yaw
  std::string yaw_problem;  // why the yaw is unavailable ("no wall ahead ..."), when !has_yaw
  int frames = 0;           // frames given
  int floor_inliers = 0;    // mean per frame that found the floor
  double floor_rms_residual = 0.0;            // mean per frame, m
  int wall_inliers = 0;                       // mean per frame that found the wall
  double wall_rms_residual = 0.0;             // mean per frame, m
  std::vector<FrameMountEstimate> per_frame;  // the frames that found the floor
  std::vector<std::string> rejected;          // why the other frames did not ("#12: ...")
  // The nominal mount with z, pitch_deg, roll_deg (and yaw_deg when has_yaw) replaced.
  CameraMount mount;
};

// One frame: the floor plane (and the wall, if asked and seen). Failures: "frame_size_mismatch"
// (the depth image is not intrinsics' size), "too_few_floor_points" (fewer than
// min_floor_points usable depths below the camera), "floor_not_found" (no plane within the
// tilt and height limits with enough inliers).
Result<FrameMountEstimate> EstimateFrameMount(const RgbdFrame& frame,
                                              const CameraIntrinsics& intrinsics,
                                              const CameraMount& nominal,
                                              const MountCalibrationOptions& options);

// Several frames of a chair standing still, averaged. A frame whose floor is further than the
// agreement limits from the frames' median (someone walked through the view) is set aside
// (listed in `rejected`); so is a frame whose wall disagrees with the others' (no yaw from it).
// Failures: "invalid_config" (options, intrinsics or a non-finite nominal mount), "no_frames",
// "frame_size_mismatch" (any frame), the most frequent per-frame failure when fewer than
// min_frame_fraction of the frames found the floor, or "frames_disagree" when too few agree.
Result<MountCalibration> CalibrateMount(const std::vector<RgbdFrame>& frames,
                                        const CameraIntrinsics& intrinsics,
                                        const CameraMount& nominal,
                                        const MountCalibrationOptions& options);

// The camera's unit up vector (base +z) in its optical frame for a pitch and roll (degrees),
// and back: the angles whose up vector is `up` (unit).
Eigen::Vector3d UpInCamera(double pitch_deg, double roll_deg);
void PitchRollFromUp(const Eigen::Vector3d& up, double& pitch_deg, double& roll_deg);
// The yaw (degrees) of a camera with that pitch and roll that sees a wall the chair faces
// squarely with this unit normal (optical frame, pointing to the camera): the yaw that makes the
// normal parallel to base -x.
double YawFromWallNormal(const Eigen::Vector3d& wall_normal, double pitch_deg, double roll_deg);

}  // namespace autochair::nav::perception
