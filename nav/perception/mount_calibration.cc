#include "nav/perception/mount_calibration.h"

#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_parallel_plane.h>
#include <pcl/sample_consensus/sac_model_perpendicular_plane.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "nav/core/angle.h"
#include "nav/core/option_ranges.h"
#include "nav/perception/depth_noise.h"
#include "nav/perception/depth_rays.h"
#include "nav/perception/depth_to_cloud.h"

namespace autochair::nav::perception {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// PCL seeds its sample generator with a constant or the clock; these expose the seed so that
// every call samples reproducibly from MountCalibrationOptions::seed.
class SeededHorizontalPlane : public pcl::SampleConsensusModelPerpendicularPlane<pcl::PointXYZ> {
 public:
  explicit SeededHorizontalPlane(const Cloud::ConstPtr& cloud)
      : pcl::SampleConsensusModelPerpendicularPlane<pcl::PointXYZ>(cloud) {}
  void Seed(unsigned seed) { rng_alg_.seed(seed); }
};
class SeededVerticalPlane : public pcl::SampleConsensusModelParallelPlane<pcl::PointXYZ> {
 public:
  explicit SeededVerticalPlane(const Cloud::ConstPtr& cloud)
      : pcl::SampleConsensusModelParallelPlane<pcl::PointXYZ>(cloud) {}
  void Seed(unsigned seed) { rng_alg_.seed(seed); }
};

// Depth quantisation of the image (1 mm steps), as a standard deviation along the axis, m.
constexpr double kQuantisationSigma = 0.001 / 3.4641016;  // 1 mm / sqrt(12)

// The axial noise of a point, projected on a plane normal: depth noise moves a point along its
// ray p / z (unit optical z), so the distance to the plane moves by sigma(z) |n . p / z|, m.
double PerpendicularSigma(const Eigen::Vector3d& p, const Eigen::Vector3d& normal) {
  const double z = p.z();
  const double axial =
      std::hypot(static_cast<double>(AxialDepthSigma(static_cast<float>(z))), kQuantisationSigma);
  return std::max(1e-4, axial * std::abs(normal.dot(p)) / z);
}

struct Plane {
  Eigen::Vector3d normal;
  double offset;
};

// Orients the plane so that the camera (the origin) is on the side its normal points to.
Plane Oriented(const Eigen::Vector3d& normal, double offset) {
  return offset < 0 ? Plane{-normal, -offset} : Plane{normal, offset};
}

// A weighted least-squares plane: the fit, its inliers' residuals, and the covariance of its
// parameters (a, b, d) where the normal is normalize(n + a e1 + b e2), e1 and e2 spanning the
// plane, and d the offset.
struct WeightedFit {
  Plane plane;
  int inliers = 0;
  double rms = 0.0;
  Eigen::Vector3d e1, e2;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

// Reselects the inliers of `plane` among `points` (band: inlier_sigmas noise sigmas, at least
// min_inlier_band) and refits by weighted least squares (weights 1/sigma^2), a few times, as
// the inliers move with the plane. nullopt when fewer than 3 points remain.
std::optional<WeightedFit> RefinePlane(const std::vector<Eigen::Vector3d>& points, Plane plane,
                                       const MountCalibrationOptions& options) {
  WeightedFit fit;
  std::vector<int> inliers;
  std::vector<double> weights;
  for (int pass = 0; pass < 4; ++pass) {
    inliers.clear();
    weights.clear();
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double sigma = PerpendicularSigma(points[i], plane.normal);
      const double band = std::max(options.min_inlier_band, options.inlier_sigmas * sigma);
      if (std::abs(plane.normal.dot(points[i]) + plane.offset) <= band) {
        inliers.push_back(static_cast<int>(i));
        weights.push_back(1.0 / (sigma * sigma));
      }
    }
    if (inliers.size() < 3) return std::nullopt;
    double weight_sum = 0.0;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < inliers.size(); ++k) {
      centroid += weights[k] * points[static_cast<std::size_t>(inliers[k])];
      weight_sum += weights[k];
    }
    centroid /= weight_sum;
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (std::size_t k = 0; k < inliers.size(); ++k) {
      const Eigen::Vector3d d = points[static_cast<std::size_t>(inliers[k])] - centroid;
      scatter += weights[k] * d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
    Eigen::Vector3d normal = solver.eigenvectors().col(0);  // smallest eigenvalue
    // Keep the previous orientation: the camera's side.
    if (normal.dot(plane.normal) < 0) normal = -normal;
    plane = Oriented(normal, -normal.dot(centroid));
  }

  // Residuals and the parameters' covariance, scaled by the fit's own chi-square so that a
  // noisier surface than the model says (a rug, a real camera) widens the errors.
  fit.plane = plane;
  fit.inliers = static_cast<int>(inliers.size());
  fit.e1 = plane.normal.unitOrthogonal();
  fit.e2 = plane.normal.cross(fit.e1);
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  double squares = 0.0, weighted_squares = 0.0;
  for (std::size_t k = 0; k < inliers.size(); ++k) {
    const Eigen::Vector3d& p = points[static_cast<std::size_t>(inliers[k])];
    const double r = plane.normal.dot(p) + plane.offset;
    squares += r * r;
    weighted_squares += weights[k] * r * r;
    const Eigen::Vector3d j(fit.e1.dot(p), fit.e2.dot(p), 1.0);
    information += weights[k] * j * j.transpose();
  }
  const double n = static_cast<double>(inliers.size());
  fit.rms = std::sqrt(squares / n);
  const double chi2 = n > 3 ? weighted_squares / (n - 3) : 1.0;
  fit.covariance = std::max(chi2, 1e-12) * information.inverse();
  return fit;
}

// The 1-sigma errors of f(normal) for each output of f, by central differences along e1, e2.
template <int N, class F>
Eigen::Matrix<double, N, 1> NormalFunctionSigma(const WeightedFit& fit, F f) {
  constexpr double kStep = 1e-6;
  Eigen::Matrix<double, N, 2> jacobian;
  const Eigen::Vector3d n = fit.plane.normal;
  for (int axis = 0; axis < 2; ++axis) {
    const Eigen::Vector3d e = axis == 0 ? fit.e1 : fit.e2;
    const Eigen::Matrix<double, N, 1> plus = f((n + kStep * e).normalized());
    const Eigen::Matrix<double, N, 1> minus = f((n - kStep * e).normalized());
    jacobian.col(axis) = (plus - minus) / (2 * kStep);
  }
  const Eigen::Matrix<double, N, N> covariance =
      jacobian * fit.covariance.topLeftCorner<2, 2>() * jacobian.transpose();
  return covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
}

// Runs seeded RANSAC on at most options.ransac_max_points of `points` (evenly spaced) and
// returns the plane and the indices (into `points`) within ransac_distance of it.
template <class Model>
std::optional<Plane> Ransac(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& axis,
                            double eps_deg, const MountCalibrationOptions& options, unsigned seed) {
  if (points.size() < 3) return std::nullopt;
  const std::size_t step =
      (points.size() + static_cast<std::size_t>(options.ransac_max_points) - 1) /
      static_cast<std::size_t>(options.ransac_max_points);
  auto cloud = std::make_shared<Cloud>();
  cloud->reserve(points.size() / step + 1);
  for (std::size_t i = 0; i < points.size(); i += step) {
    const Eigen::Vector3f p = points[i].cast<float>();
    cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  if (cloud->size() < 3) return std::nullopt;
  auto model = std::make_shared<Model>(cloud);
  model->Seed(seed);
  model->setAxis(axis.cast<float>());
  model->setEpsAngle(DegToRad(eps_deg));
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, options.ransac_distance);
  ransac.setMaxIterations(options.ransac_iterations);
  // "No model" is an expected answer here (no floor in view), which PCL would print as an
  // error on stderr: quiet for the call, then the caller's verbosity again.
  const pcl::console::VERBOSITY_LEVEL verbosity = pcl::console::getVerbosityLevel();
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  const bool found = ransac.computeModel();
  pcl::console::setVerbosityLevel(verbosity);
  if (!found) return std::nullopt;
  Eigen::VectorXf c;
  ransac.getModelCoefficients(c);
  if (c.size() < 4) return std::nullopt;
  const Eigen::Vector3d normal = c.head<3>().cast<double>();
  const double norm = normal.norm();
  if (!(norm > 0)) return std::nullopt;
  return Oriented(normal / norm, static_cast<double>(c[3]) / norm);
}

// Drops the points within ransac_distance of a plane (to look for the next one).
void RemovePlane(std::vector<Eigen::Vector3d>& points, const Plane& plane, double distance) {
  std::erase_if(points, [&](const Eigen::Vector3d& p) {
    return std::abs(plane.normal.dot(p) + plane.offset) <= distance;
  });
}

std::string Format(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

// The level frame of the camera (base axes turned by the mount's yaw) from its optical frame.
Eigen::Matrix3d LevelFromOptical(double pitch_deg, double roll_deg) {
  CameraMount m;
  m.pitch_deg = pitch_deg;
  m.roll_deg = roll_deg;
  m.yaw_deg = 0.0;
  return m.base_T_camera().linear();
}

// The wall part of one frame: sets has_yaw, wall, yaw or yaw_problem.
void EstimateYaw(const std::vector<Eigen::Vector3d>& all_points, const CameraMount& nominal,
                 const MountCalibrationOptions& options, FrameMountEstimate& estimate) {
  const Eigen::Vector3d up = estimate.floor.normal;
  std::vector<Eigen::Vector3d> candidates;
  for (const Eigen::Vector3d& p : all_points) {
    if (up.dot(p) + estimate.floor.offset > options.wall_min_height) candidates.push_back(p);
  }
  if (static_cast<int>(candidates.size()) < options.min_wall_points) {
    estimate.yaw_problem = "no wall ahead: " + std::to_string(candidates.size()) +
                           " points above the floor, need " +
                           std::to_string(options.min_wall_points);
    return;
  }
  std::string problem = "no vertical plane found";
  for (int attempt = 0; attempt < 3; ++attempt) {
    auto plane = Ransac<SeededVerticalPlane>(candidates, up, options.wall_max_tilt_deg, options,
                                             static_cast<unsigned>(options.seed) + 101 + attempt);
    if (!plane) break;
    auto fit = RefinePlane(candidates, *plane, options);
    if (!fit) break;
    const Eigen::Vector3d& w = fit->plane.normal;
    const double tilt_deg = RadToDeg(std::asin(std::min(1.0, std::abs(w.dot(up)))));
    const double yaw_deg = YawFromWallNormal(w, estimate.pitch_deg, estimate.roll_deg);
    const double yaw_error = RadToDeg(NormalizeAngle(DegToRad(yaw_deg - nominal.yaw_deg)));
    // A side wall, or furniture at an angle: look for the next plane.
    if (std::abs(yaw_error) > options.wall_max_yaw_deg) {
      problem = "the largest vertical plane is " + Format(yaw_error, 1) +
                " degrees off the nominal view: no wall faced squarely";
      RemovePlane(candidates, *plane, options.ransac_distance);
      continue;
    }
    if (tilt_deg > options.wall_max_tilt_deg) {
      problem = "the wall leans " + Format(tilt_deg, 1) + " degrees from vertical";
      RemovePlane(candidates, *plane, options.ransac_distance);
      continue;
    }
    if (fit->inliers < options.min_wall_points) {
      problem = "the wall ahead has " + std::to_string(fit->inliers) + " points, need " +
                std::to_string(options.min_wall_points);
      break;
    }
    estimate.has_yaw = true;
    estimate.wall = PlaneFit{w, fit->plane.offset, fit->inliers, fit->rms};
    estimate.yaw_deg = yaw_deg;
    const double pitch = estimate.pitch_deg, roll = estimate.roll_deg;
    estimate.yaw_fit_sigma_deg = NormalFunctionSigma<1>(*fit, [&](const Eigen::Vector3d& n) {
      return Eigen::Matrix<double, 1, 1>(YawFromWallNormal(n, pitch, roll));
    })(0);
    estimate.yaw_problem.clear();
    return;
  }
  estimate.yaw_problem = problem;
}

Result<FrameMountEstimate> EstimateWithRays(const RgbdFrame& frame, const DepthRays& rays,
                                            const CameraIntrinsics& intrinsics,
                                            const CameraMount& nominal,
                                            const MountCalibrationOptions& options) {
  const double min_range = std::max(options.min_range, intrinsics.min_range);
  const double max_range = std::min(options.max_range, intrinsics.max_range);
  OrganizedCloud cloud;
  if (Status s = DepthToCloud(frame, rays, min_range, max_range, cloud); !s.ok()) {
    if (s.code() == "frame_size_mismatch") return s;
    return Status::Error("too_few_floor_points", "no usable depth: " + s.message());
  }
  // Floor candidates: points well below the camera by the nominal mount. RANSAC then asks for
  // a plane within the tilt limit of the nominal up, so walls and furniture sides stay out.
  const Eigen::Vector3d nominal_up = UpInCamera(nominal.pitch_deg, nominal.roll_deg);
  std::vector<Eigen::Vector3d> all_points, candidates;
  all_points.reserve(static_cast<std::size_t>(cloud.valid_count));
  for (int i = 0; i < static_cast<int>(cloud.points.size()); ++i) {
    if (!cloud.valid(i)) continue;
    const Eigen::Vector3d p = cloud.points[static_cast<std::size_t>(i)].cast<double>();
    all_points.push_back(p);
    if (nominal_up.dot(p) < -options.below_camera) candidates.push_back(p);
  }
  if (static_cast<int>(candidates.size()) < options.min_floor_points) {
    return Status::Error("too_few_floor_points",
                         std::to_string(candidates.size()) +
                             " usable depths below the camera, need " +
                             std::to_string(options.min_floor_points) +
                             ": point the camera at a clear patch of floor");
  }

  // The largest near-horizontal plane at a plausible height is the floor; a table top or a bed
  // (too high) is set aside and the next one tried.
  std::string problem =
      "no plane within " + Format(options.floor_max_tilt_deg, 0) + " degrees of the nominal up";
  std::vector<Eigen::Vector3d> search = candidates;
  for (int attempt = 0; attempt < 3; ++attempt) {
    auto plane =
        Ransac<SeededHorizontalPlane>(search, nominal_up, options.floor_max_tilt_deg, options,
                                      static_cast<unsigned>(options.seed) + attempt);
    if (!plane) break;
    auto fit = RefinePlane(candidates, *plane, options);
    if (!fit) break;
    const Eigen::Vector3d& n = fit->plane.normal;
    const double height = fit->plane.offset;
    const double tilt_deg = RadToDeg(std::acos(std::clamp(n.dot(nominal_up), -1.0, 1.0)));
    if (std::abs(height - nominal.z) > options.max_height_error ||
        tilt_deg > options.floor_max_tilt_deg) {
      problem = "the largest level plane lies " + Format(height, 3) + " m below the camera (" +
                Format(tilt_deg, 1) + " degrees from the nominal up), nominal height " +
                Format(nominal.z, 3) + " m";
      RemovePlane(search, *plane, options.ransac_distance);
      continue;
    }
    if (fit->inliers < options.min_floor_points) {
      problem = "the floor plane has " + std::to_string(fit->inliers) + " points, need " +
                std::to_string(options.min_floor_points);
      break;
    }
    FrameMountEstimate estimate;
    estimate.sequence = frame.sequence;
    estimate.floor = PlaneFit{n, height, fit->inliers, fit->rms};
    estimate.height = height;
    PitchRollFromUp(n, estimate.pitch_deg, estimate.roll_deg);
    estimate.height_fit_sigma = std::sqrt(std::max(0.0, fit->covariance(2, 2)));
    const Eigen::Vector2d angle_sigma = NormalFunctionSigma<2>(*fit, [](const Eigen::Vector3d& u) {
      Eigen::Vector2d pr;
      PitchRollFromUp(u, pr.x(), pr.y());
      return pr;
    });
    estimate.pitch_fit_sigma_deg = angle_sigma.x();
    estimate.roll_fit_sigma_deg = angle_sigma.y();
    if (options.estimate_yaw) {
      EstimateYaw(all_points, nominal, options, estimate);
    } else {
      estimate.yaw_problem = "not asked for";
    }
    return estimate;
  }
  return Status::Error("floor_not_found", problem);
}

Status CheckInputs(const CameraIntrinsics& intrinsics, const CameraMount& nominal,
                   const MountCalibrationOptions& options) {
  if (Status s = CheckOptionRanges(options); !s.ok()) return s;
  if (Status s = options.Validate(); !s.ok()) return s;
  if (Status s = CheckOptionRanges(intrinsics); !s.ok()) return s;
  if (Status s = intrinsics.Validate(); !s.ok()) return s;
  for (double v :
       {nominal.x, nominal.y, nominal.z, nominal.pitch_deg, nominal.roll_deg, nominal.yaw_deg}) {
    if (!std::isfinite(v)) {
      return Status::Error("invalid_config", "the nominal camera mount is not finite");
    }
  }
  return Status::Ok();
}

// The median of f over the items (the upper one of an even count).
template <class T, class F>
double Median(const std::vector<T>& items, F f) {
  std::vector<double> v;
  v.reserve(items.size());
  for (const T& item : items) v.push_back(f(item));
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Mean, spread and uncertainty of one quantity over the frames.
MountValue Combine(const std::vector<double>& values, const std::vector<double>& fit_sigmas) {
  MountValue out;
  out.frames = static_cast<int>(values.size());
  if (values.empty()) return out;
  const double n = static_cast<double>(values.size());
  for (double v : values) out.value += v;
  out.value /= n;
  if (values.size() > 1) {
    double squares = 0.0;
    for (double v : values) squares += (v - out.value) * (v - out.value);
    out.spread = std::sqrt(squares / (n - 1));
  }
  for (double s : fit_sigmas) out.fit_sigma += s;
  out.fit_sigma /= n;
  out.sigma = std::max(out.spread, out.fit_sigma) / std::sqrt(n);
  return out;
}

}  // namespace

Eigen::Vector3d UpInCamera(double pitch_deg, double roll_deg) {
  return LevelFromOptical(pitch_deg, roll_deg).transpose() * Eigen::Vector3d::UnitZ();
}

void PitchRollFromUp(const Eigen::Vector3d& up, double& pitch_deg, double& roll_deg) {
  // For base_T_camera = Ry(pitch) Rx(roll) level, base up in the optical frame is
  // (-cos p sin r, -cos p cos r, -sin p).
  pitch_deg = RadToDeg(std::asin(std::clamp(-up.z(), -1.0, 1.0)));
  roll_deg = RadToDeg(std::atan2(-up.x(), -up.y()));
}

double YawFromWallNormal(const Eigen::Vector3d& wall_normal, double pitch_deg, double roll_deg) {
  // In the camera's level frame a wall faced squarely has the normal Rz(-yaw) (-1, 0, 0) =
  // (-cos yaw, sin yaw, 0).
  const Eigen::Vector3d v = LevelFromOptical(pitch_deg, roll_deg) * wall_normal;
  return RadToDeg(std::atan2(v.y(), -v.x()));
}

Result<FrameMountEstimate> EstimateFrameMount(const RgbdFrame& frame,
                                              const CameraIntrinsics& intrinsics,
                                              const CameraMount& nominal,
                                              const MountCalibrationOptions& options) {
  if (Status s = CheckInputs(intrinsics, nominal, options); !s.ok()) return s;
  const DepthRays rays(intrinsics, Eigen::Isometry3d::Identity(), options.decimation);
  return EstimateWithRays(frame, rays, intrinsics, nominal, options);
}

Result<MountCalibration> CalibrateMount(const std::vector<RgbdFrame>& frames,
                                        const CameraIntrinsics& intrinsics,
                                        const CameraMount& nominal,
                                        const MountCalibrationOptions& options) {
  if (Status s = CheckInputs(intrinsics, nominal, options); !s.ok()) return s;
  if (frames.empty()) return Status::Error("no_frames", "no depth frames to calibrate on");
  // Rays in the optical frame: the points come out in camera coordinates.
  const DepthRays rays(intrinsics, Eigen::Isometry3d::Identity(), options.decimation);
  MountCalibration out;
  out.frames = static_cast<int>(frames.size());
  std::map<std::string, int> failures;
  std::string first_message;
  for (const RgbdFrame& frame : frames) {
    auto estimate = EstimateWithRays(frame, rays, intrinsics, nominal, options);
    if (!estimate.ok()) {
      if (estimate.status().code() == "frame_size_mismatch") return estimate.status();
      ++failures[estimate.status().code()];
      if (first_message.empty()) first_message = estimate.status().message();
      out.rejected.push_back("frame " + std::to_string(frame.sequence) + ": " +
                             estimate.status().ToString());
      continue;
    }
    out.per_frame.push_back(std::move(estimate).value());
  }
  const int needed = std::max(
      1, static_cast<int>(
             std::ceil(options.min_frame_fraction * static_cast<double>(out.frames) - 1e-9)));
  if (static_cast<int>(out.per_frame.size()) < needed) {
    std::string code = "floor_not_found";
    int most = 0;
    for (const auto& [c, count] : failures) {
      if (count > most) code = c, most = count;
    }
    return Status::Error(code, "the floor was found in " + std::to_string(out.per_frame.size()) +
                                   " of " + std::to_string(out.frames) + " frames (need " +
                                   std::to_string(needed) + "): " + first_message);
  }

  // Frames that disagree with the median floor are set aside: a person crossing the view, a
  // bump of the chair.
  const double median_height = Median(out.per_frame, [](const auto& e) { return e.height; });
  const double median_pitch = Median(out.per_frame, [](const auto& e) { return e.pitch_deg; });
  const double median_roll = Median(out.per_frame, [](const auto& e) { return e.roll_deg; });
  std::vector<FrameMountEstimate> agreeing;
  for (FrameMountEstimate& e : out.per_frame) {
    if (std::abs(e.height - median_height) > options.agreement_height ||
        std::abs(e.pitch_deg - median_pitch) > options.agreement_deg ||
        std::abs(e.roll_deg - median_roll) > options.agreement_deg) {
      out.rejected.push_back("frame " + std::to_string(e.sequence) + ": floor at " +
                             Format(e.height, 3) + " m, " + Format(e.pitch_deg, 2) + "/" +
                             Format(e.roll_deg, 2) + " deg disagrees with the other frames' " +
                             Format(median_height, 3) + " m, " + Format(median_pitch, 2) + "/" +
                             Format(median_roll, 2) + " deg");
      continue;
    }
    agreeing.push_back(std::move(e));
  }
  out.per_frame = std::move(agreeing);
  if (static_cast<int>(out.per_frame.size()) < needed) {
    return Status::Error("frames_disagree",
                         "only " + std::to_string(out.per_frame.size()) + " of " +
                             std::to_string(out.frames) + " frames agree on the floor (need " +
                             std::to_string(needed) + "): keep the chair still and the view clear");
  }

  // The yaw: frames with a wall, as offsets from the first one's (so that +179 and -179 average
  // to 180), those near the median kept.
  std::vector<FrameMountEstimate*> walls;
  std::map<std::string, int> yaw_problems;
  for (FrameMountEstimate& e : out.per_frame) {
    if (e.has_yaw) {
      if (!walls.empty()) {
        e.yaw_deg = walls.front()->yaw_deg +
                    RadToDeg(NormalizeAngle(DegToRad(e.yaw_deg - walls.front()->yaw_deg)));
      }
      walls.push_back(&e);
    } else {
      ++yaw_problems[e.yaw_problem];
    }
  }
  const double median_yaw =
      walls.empty() ? 0.0 : Median(walls, [](const auto* e) { return e->yaw_deg; });
  std::vector<FrameMountEstimate*> agreeing_walls;
  double lowest_yaw = median_yaw, highest_yaw = median_yaw;
  for (FrameMountEstimate* e : walls) {
    lowest_yaw = std::min(lowest_yaw, e->yaw_deg);
    highest_yaw = std::max(highest_yaw, e->yaw_deg);
    if (std::abs(e->yaw_deg - median_yaw) <= options.agreement_deg) {
      agreeing_walls.push_back(e);
    } else {
      e->has_yaw = false;
      e->yaw_problem = "its wall gives a yaw " + Format(e->yaw_deg, 2) + " deg, the others' " +
                       Format(median_yaw, 2) + " deg";
    }
  }

  std::vector<double> h, hs, p, ps, r, rs, y, ys;
  double floor_inliers = 0, floor_rms = 0, wall_inliers = 0, wall_rms = 0;
  for (const FrameMountEstimate& e : out.per_frame) {
    h.push_back(e.height);
    hs.push_back(e.height_fit_sigma);
    p.push_back(e.pitch_deg);
    ps.push_back(e.pitch_fit_sigma_deg);
    r.push_back(e.roll_deg);
    rs.push_back(e.roll_fit_sigma_deg);
    floor_inliers += e.floor.inliers;
    floor_rms += e.floor.rms_residual;
  }
  for (const FrameMountEstimate* e : agreeing_walls) {
    y.push_back(e->yaw_deg);
    ys.push_back(e->yaw_fit_sigma_deg);
    wall_inliers += e->wall.inliers;
    wall_rms += e->wall.rms_residual;
  }
  const double used = static_cast<double>(out.per_frame.size());
  out.height = Combine(h, hs);
  out.pitch_deg = Combine(p, ps);
  out.roll_deg = Combine(r, rs);
  out.floor_inliers = static_cast<int>(std::lround(floor_inliers / used));
  out.floor_rms_residual = floor_rms / used;
  const int yaw_needed =
      std::max(1, static_cast<int>(std::ceil(options.min_frame_fraction * used - 1e-9)));
  out.mount = nominal;
  out.mount.z = out.height.value;
  out.mount.pitch_deg = out.pitch_deg.value;
  out.mount.roll_deg = out.roll_deg.value;
  if (static_cast<int>(y.size()) >= yaw_needed) {
    out.has_yaw = true;
    out.yaw_deg = Combine(y, ys);
    out.yaw_deg.value = RadToDeg(NormalizeAngle(DegToRad(out.yaw_deg.value)));
    out.wall_inliers = static_cast<int>(std::lround(wall_inliers / static_cast<double>(y.size())));
    out.wall_rms_residual = wall_rms / static_cast<double>(y.size());
    out.mount.yaw_deg = out.yaw_deg.value;
  } else if (static_cast<int>(walls.size()) >= yaw_needed) {
    out.yaw_problem = "the walls seen disagree (yaw " + Format(lowest_yaw, 1) + " to " +
                      Format(highest_yaw, 1) +
                      " deg over the frames): face one plain wall squarely";
  } else {
    std::string problem;
    int most = 0;
    for (const auto& [text, count] : yaw_problems) {
      if (count > most) problem = text, most = count;
    }
    out.yaw_problem = walls.empty()
                          ? problem
                          : "a wall was found in " + std::to_string(walls.size()) + " of " +
                                std::to_string(out.per_frame.size()) + " frames: " + problem;
  }
  for (FrameMountEstimate* e : walls) e->yaw_deg = RadToDeg(NormalizeAngle(DegToRad(e->yaw_deg)));
  return out;
}

}  // namespace autochair::nav::perception
