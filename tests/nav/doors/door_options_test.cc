#include "nav/doors/door_options.h"

#include <gtest/gtest.h>

namespace autochair::nav::doors {
namespace {

TEST(DoorOptionsTest, DefaultsAreValid) { EXPECT_TRUE(DoorOptions{}.Validate().ok()); }

TEST(DoorOptionsTest, BadCombinationsAreRejected) {
  DoorOptions band;
  band.band_min_z = 1.0;
  band.band_max_z = 0.9;
  EXPECT_EQ(band.Validate().code(), "invalid_config");
  DoorOptions header;
  header.band_max_z = 1.4;
  header.min_header_height = 1.2;
  EXPECT_EQ(header.Validate().code(), "invalid_config");
  DoorOptions clusters;
  clusters.cluster_tolerance = 0.04;  // below 1.5 voxels of 0.03
  EXPECT_EQ(clusters.Validate().code(), "invalid_config");
  DoorOptions range;
  range.ransac_iterations = 0;
  EXPECT_EQ(range.Validate().code(), "invalid_config");
  DoorOptions widths;
  widths.min_candidate_width = 2.0;
  EXPECT_EQ(widths.Validate().code(), "invalid_config");
}

}  // namespace
}  // namespace autochair::nav::doors
