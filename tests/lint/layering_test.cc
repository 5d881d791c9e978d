#include "tests/lint/layering.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace autochair::lint {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::SizeIs;

TEST(LayeringTest, TheSourceTreeFollowsTheDesignTable) {
  const auto files = ReadSourceTree(AUTOCHAIR_SOURCE_DIR);
  ASSERT_FALSE(files.empty());
  EXPECT_THAT(CheckLayering(files), IsEmpty());
}

TEST(LayeringTest, NavIncludingBeastIsRefused) {
  const auto problems =
      CheckLayering({{"nav/costmap/layer.cc", "#include <boost/beast/http.hpp>\n"}});
  ASSERT_THAT(problems, SizeIs(1));
  EXPECT_THAT(problems[0], HasSubstr("nav/costmap/layer.cc:1"));
  EXPECT_THAT(problems[0], HasSubstr("Beast"));
}

TEST(LayeringTest, NavIncludingSqliteOrDevicesIsRefused) {
  EXPECT_THAT(CheckLayering({{"nav/slam/graph.h", "#pragma once\n#include <sqlite3.h>\n"}}),
              SizeIs(1));
  EXPECT_THAT(CheckLayering({{"nav/core/x.cc", "#include <termios.h>\n"}}), SizeIs(1));
  EXPECT_THAT(CheckLayering({{"nav/core/x.cc", "  #  include <linux/videodev2.h>\n"}}), SizeIs(1));
}

TEST(LayeringTest, HwMayIncludeOnlyNavCore) {
  EXPECT_THAT(CheckLayering({{"hw/sim/camera.cc", "#include \"nav/core/pose2.h\"\n"}}), IsEmpty());
  const auto problems =
      CheckLayering({{"hw/driver/driver.cc", "#include \"nav/perception/cloud.h\"\n"}});
  ASSERT_THAT(problems, SizeIs(1));
  EXPECT_THAT(problems[0], HasSubstr("hw/ may not depend on nav/perception/"));
  EXPECT_THAT(CheckLayering({{"hw/a.cc", "#include \"server/runtime/runtime.h\"\n"}}), SizeIs(1));
}

TEST(LayeringTest, NavModulesFollowTheirColumn) {
  EXPECT_THAT(CheckLayering({{"nav/planning/a.cc", "#include \"nav/costmap/costmap.h\"\n"}}),
              IsEmpty());
  EXPECT_THAT(CheckLayering({{"nav/costmap/a.cc", "#include \"nav/planning/planner.h\"\n"}}),
              SizeIs(1));
  EXPECT_THAT(CheckLayering({{"nav/core/a.cc", "#include \"nav/slam/graph.h\"\n"}}), SizeIs(1));
  EXPECT_THAT(CheckLayering({{"nav/executive/a.cc", "#include \"nav/doors/detector.h\"\n"}}),
              IsEmpty());
  EXPECT_THAT(CheckLayering({{"nav/core/a.cc", "#include <pcl/point_types.h>\n"}}), SizeIs(1));
  EXPECT_THAT(CheckLayering({{"nav/perception/a.cc", "#include <pcl/point_types.h>\n"}}),
              IsEmpty());
  EXPECT_THAT(CheckLayering({{"nav/core/a.cc", "#include \"hw/sim/world.h\"\n"}}), SizeIs(1));
  EXPECT_THAT(CheckLayering({{"maps/store.cc", "#include \"server/api/x.h\"\n"}}), SizeIs(1));
}

TEST(LayeringTest, ServerAndTestsMayIncludeAnything) {
  EXPECT_THAT(CheckLayering({{"server/app/app.cc",
                              "#include <boost/beast.hpp>\n#include \"nav/slam/graph.h\"\n"
                              "#include \"hw/sim/world.h\"\n#include <sqlite3.h>\n"}}),
              IsEmpty());
}

}  // namespace
}  // namespace autochair::lint
