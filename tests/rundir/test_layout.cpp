// The run directory's names: the lists the README tables give, one definition each.
#include <gtest/gtest.h>

#include "iceload/rundir/layout.hpp"

using namespace iceload::rundir;

namespace {
std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v)
    s += (s.empty() ? "" : ",") + x;
  return s;
}
}  // namespace

TEST(Layout, SensorColumnsAreTheReadmes) {
  EXPECT_EQ(joined(imu_columns()), "t,fx,fy,fz,wx,wy,wz");
  EXPECT_EQ(joined(gnss_columns()), "t,lat,lon,alt");
  EXPECT_EQ(joined(heading_columns()), "t,heading");
  EXPECT_EQ(joined(wind_columns()), "t,speed,angle");
  EXPECT_EQ(joined(propulsion_columns()),
            "t,rpm_port,rpm_stbd,pd_port,pd_stbd,rudder_port,rudder_stbd");
  EXPECT_EQ(joined(speed_log_columns()), "t,speed_along,speed_across");
  EXPECT_EQ(std::string(kSpeedLogFile), "sensors/speed_log.csv");
  EXPECT_EQ(joined(truth_motion_columns()),
            "t,n,e,d,roll,pitch,yaw,u,v,w,p,q,r,ax,ay,az,alphax,alphay,alphaz");
  EXPECT_EQ(imu_file(3), "sensors/imu3.csv");
}

TEST(Layout, TruthLoadsHaveSixDofsPerComponentThenContacts) {
  const std::vector<std::string>& c = truth_load_columns();
  ASSERT_EQ(c.size(), 1u + 6u * kTruthLoadComponents.size() + 1u);
  EXPECT_EQ(c.front(), "t");
  EXPECT_EQ(c[1], "ice_X");
  EXPECT_EQ(c[6], "ice_N");
  EXPECT_EQ(c[7], "hydro_X");
  EXPECT_EQ(c[c.size() - 2], "added_mass_N");
  EXPECT_EQ(c.back(), "contacts");
}

TEST(Layout, EstimateColumnsFollowTheDofsAndTheUncertainty) {
  const std::array<bool, 6> xyn = {true, true, false, false, false, true};
  const std::vector<std::string> paper = estimate_columns(xyn, false);
  const size_t motion = estimate_motion_columns().size();
  ASSERT_EQ(paper.size(), motion + 5 * 3 + 1);  // + quality
  EXPECT_EQ(paper[motion], "inertia_X");
  EXPECT_EQ(paper[motion + 2], "inertia_N");
  EXPECT_EQ(paper[paper.size() - 2], "ice_N");
  EXPECT_EQ(paper.back(), "quality");  // numerical health, always last
  const std::vector<std::string> aided = estimate_columns(xyn, true);
  ASSERT_EQ(aided.size(), paper.size() + 3 + 3 + 4 + 2);
  EXPECT_EQ(aided[paper.size() - 1], "ice_sigma_X");
  EXPECT_EQ(aided[paper.size() + 2], "ice_sigma_slow_X");
  EXPECT_EQ(aided[aided.size() - 4], "imus");
  EXPECT_EQ(aided[aided.size() - 2], "current_e");
  EXPECT_EQ(aided.back(), "quality");
  EXPECT_EQ(load_column("ice_sigma", 3), "ice_sigma_K");
  EXPECT_TRUE(is_moment(3) && !is_moment(2));
}
