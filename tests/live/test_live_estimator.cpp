// The alignment of iceload live (live/live_estimator.hpp), without a network: lines with their
// arrival times and sources in, the calls a pipeline receives out, in order.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <string>
#include <vector>

#include "iceload/estimator/quality.hpp"
#include "iceload/live/live_estimator.hpp"
#include "iceload/live/wire.hpp"
#include "iceload/nmea/format.hpp"

namespace iceload::live {
namespace {

constexpr double kT0 = 1440072000.0;  // 2015-08-20T12:00:00Z

// A pipeline that writes down what it is given.
class Recorder final : public Pipeline {
 public:
  explicit Recorder(std::vector<std::string>& log) : log_(log) {}
  PipelineKind kind() const override { return PipelineKind::paper; }
  std::array<bool, 6> estimated_dofs() const override {
    return {true, true, false, true, false, true};
  }
  void on_gnss(const GnssFix& f) override { log_.push_back(fmt::format("gnss {:.3f}", f.t)); }
  void on_heading(const HeadingSample& s) override {
    log_.push_back(fmt::format("heading {:.3f}", s.t));
  }
  void on_wind(const WindSample& s) override { log_.push_back(fmt::format("wind {:.3f}", s.t)); }
  void on_propulsion(const PropulsionSample& p) override {
    log_.push_back(
        fmt::format("propulsion {:.3f} rpm {:.1f} {:.1f}", p.t, p.state.rpm[0], p.state.rpm[1]));
  }
  bool on_imu(const ImuEpoch& e, Estimate& out) override {
    std::string valid;
    for (int k = 0; k < e.count; ++k)
      valid += e.valid[size_t(k)] ? '1' : '0';
    log_.push_back(fmt::format("imu {:.3f} {}", e.t, valid));
    out = Estimate{};
    out.t = e.t;
    return true;
  }

 private:
  std::vector<std::string>& log_;
};

struct Harness {
  explicit Harness(LiveOptions options = {}) {
    vessel.imus.resize(2);
    est = std::make_unique<LiveEstimator>(vessel, std::make_unique<Recorder>(log), options,
                                          [this](const Estimate& e, double ready) {
                                            estimates.push_back({e.quality, ready});
                                          });
  }
  void line(std::string text, double arrival, int source = 1) {
    est->on_line(InLine{std::move(text), arrival, source, false});
  }
  void imu(int k, std::uint64_t seq, double t, double arrival, int source = 1) {
    ImuLine s;
    s.imu = k, s.seq = seq, s.t = t, s.values = {0, 0, -9.81, 0, 0, 0};
    line(format_imu_line(s), arrival, source);
  }
  static std::string stamped(double t, const std::string& sentence) {
    return format_stamp(t) + " " + sentence;
  }
  VesselParams vessel;
  std::vector<std::string> log;
  struct Out {
    std::uint32_t quality;
    double ready;
  };
  std::vector<Out> estimates;
  std::unique_ptr<LiveEstimator> est;
};

TEST(LiveEstimator, OneSourceReleasesAnEpochWhenALaterLineArrives) {
  Harness h;
  h.line(Harness::stamped(kT0, nmea::format_hdt("HE", 10.0)), 1.000);
  h.imu(1, 0, kT0, 1.001);
  h.imu(2, 0, kT0, 1.002);
  EXPECT_EQ(h.log.size(), 0u) << "a heading at t could still come";
  h.line(Harness::stamped(kT0 + 0.005, nmea::format_hdt("HE", 10.1)), 1.006);
  ASSERT_EQ(h.log, (std::vector<std::string>{"heading 0.000", "imu 0.000 11"}));
  ASSERT_EQ(h.estimates.size(), 1u);
  EXPECT_EQ(h.estimates[0].ready, 1.006);  // the line that released it
  h.imu(1, 1, kT0 + 0.01, 1.011);
  h.imu(2, 1, kT0 + 0.01, 1.012);
  h.est->finish();
  EXPECT_EQ(h.log, (std::vector<std::string>{"heading 0.000", "imu 0.000 11", "heading 0.005",
                                             "imu 0.010 11"}));
  EXPECT_EQ(h.est->stats().t0_unix, kT0);
  EXPECT_EQ(h.est->stats().epochs_incomplete, 0);
}

TEST(LiveEstimator, ASlowerSourceHoldsTheEpochForTheAlignmentWaitAtMost) {
  LiveOptions o;
  o.alignment_wait = 0.2;
  Harness h(o);
  h.line(Harness::stamped(kT0 - 0.1, nmea::format_hdt("HE", 10.0)), 0.95, 2);
  h.imu(1, 0, kT0, 1.00);
  h.imu(2, 0, kT0, 1.00);
  h.imu(1, 1, kT0 + 0.01, 1.01);
  h.imu(2, 1, kT0 + 0.01, 1.01);
  EXPECT_EQ(h.log.size(), 0u) << "source 2 has not passed t";
  EXPECT_DOUBLE_EQ(h.est->next_deadline(), 1.2);
  h.est->on_time(1.1);
  EXPECT_EQ(h.log.size(), 0u);
  // a row of source 2 before t: it joins the epoch
  h.line(Harness::stamped(kT0 - 0.05, nmea::format_hdt("HE", 10.0)), 1.15, 2);
  EXPECT_EQ(h.log.size(), 0u);
  h.est->on_time(1.2);  // the first epoch's wait is over
  ASSERT_EQ(h.log, (std::vector<std::string>{"heading 0.000", "heading 0.050", "imu 0.100 11"}));
  EXPECT_DOUBLE_EQ(h.estimates[0].ready, 1.2);  // the deadline: the wait is not latency
  EXPECT_EQ(h.est->stats().t0_unix, kT0 - 0.1);
  // a row for a time already released is late: dropped, counted, the next row flagged
  h.line(Harness::stamped(kT0 - 0.01, nmea::format_hdt("HE", 10.0)), 1.205, 2);
  EXPECT_EQ(h.est->stats().nav[size_t(ingest::NavStream::heading)].late, 1);
  h.imu(1, 2, kT0 + 0.02, 1.2055);
  EXPECT_EQ(h.estimates.size(), 1u) << "source 2 has not passed the second epoch";
  h.line(Harness::stamped(kT0 + 0.02, nmea::format_hdt("HE", 10.0)), 1.206, 2);
  ASSERT_EQ(h.estimates.size(), 2u);  // both sources passed the second epoch
  EXPECT_EQ(h.log.back(), "imu 0.110 11");
  EXPECT_TRUE(h.estimates[1].quality & kQualitySampleDropped);
  EXPECT_FALSE(h.estimates[0].quality & kQualitySampleDropped);
}

TEST(LiveEstimator, ASilentSourceHoldsNothingAfterItsTimeout) {
  LiveOptions o;
  o.alignment_wait = 5.0, o.source_timeout = 2.0;
  Harness h(o);
  h.line(Harness::stamped(kT0 - 1.0, nmea::format_hdt("HE", 10.0)), 0.0, 2);
  h.imu(1, 0, kT0, 2.5);
  h.imu(2, 0, kT0, 2.5);
  h.imu(1, 1, kT0 + 0.01, 2.51);
  EXPECT_EQ(h.log, (std::vector<std::string>{"heading 0.000", "imu 1.000 11"}))
      << "source 2 was silent for 2.5 s > 2 s";
}

TEST(LiveEstimator, AnIncompleteEpochGoesWithItsIMUsMissingAndLossesAreCounted) {
  Harness h;
  h.imu(1, 0, kT0, 1.0);
  h.imu(2, 0, kT0, 1.0);
  h.imu(1, 1, kT0 + 0.01, 1.01);  // IMU 2's sample 1 lost
  h.imu(1, 2, kT0 + 0.02, 1.02);
  h.imu(2, 2, kT0 + 0.02, 1.02);
  h.est->finish();
  EXPECT_EQ(h.log, (std::vector<std::string>{"imu 0.000 11", "imu 0.010 10", "imu 0.020 11"}));
  EXPECT_EQ(h.est->stats().epochs_incomplete, 1);
  EXPECT_EQ(h.est->stats().imu_lost, 1);
  // a repeated sequence number is out of order; a malformed line is counted
  h.imu(1, 2, kT0 + 0.03, 1.03);
  h.line("IMU,1,3,x,0,0,0,0,0,0", 1.04);
  h.imu(3, 0, kT0 + 0.03, 1.03);  // the vessel has two IMUs
  EXPECT_EQ(h.est->stats().imu.out_of_order, 1);
  EXPECT_EQ(h.est->stats().imu_malformed, 2);
}

TEST(LiveEstimator, UnstampedSentencesAreMappedOntoTheImuClock) {
  Harness h;
  h.line(nmea::format_hdt("HE", 10.0), 0.5);  // before any IMU line: no clock yet
  EXPECT_EQ(h.est->stats().nmea_unstamped_early, 1);
  h.imu(1, 0, kT0, 5.004);  // 4 ms late
  h.imu(2, 0, kT0, 5.004);
  h.imu(1, 1, kT0 + 0.01, 5.011);  // 1 ms late: the least delay sets the clock
  h.imu(2, 1, kT0 + 0.01, 5.011);
  h.line(nmea::format_hdt("HE", 10.0), 5.05);
  h.imu(1, 2, kT0 + 0.05, 5.051);
  h.imu(2, 2, kT0 + 0.05, 5.051);
  h.est->finish();
  // 5.05 s on the wall is kT0 + 0.01 + (5.05 − 5.011) on the IMU clock: 0.049 s
  EXPECT_EQ(h.log, (std::vector<std::string>{"imu 0.000 11", "imu 0.010 11", "heading 0.049",
                                             "imu 0.050 11"}));
}

TEST(LiveEstimator, BothShaftsOfOneTimeMakeOnePropulsionRow) {
  Harness h;
  const double t = kT0;
  h.line(Harness::stamped(t, nmea::format_rsa("RC", 1.0, 1.0)), 1.0);
  h.line(Harness::stamped(t, nmea::format_rpm("RC", 1, 100.0, 80.0)), 1.0);
  h.line(Harness::stamped(t, nmea::format_rpm("RC", 2, -100.0, 80.0)), 1.0);
  h.line(Harness::stamped(t + 1.0, nmea::format_rpm("RC", 1, 110.0, 80.0)), 1.0);
  h.line(Harness::stamped(t + 1.0, nmea::format_rpm("RC", 2, -110.0, 80.0)), 1.0);
  h.imu(1, 0, t + 1.0, 1.1);
  h.imu(2, 0, t + 1.0, 1.1);
  h.est->finish();
  // the second shaft's sentence replaces the row the first made (port, starboard; ahead > 0)
  EXPECT_EQ(h.log, (std::vector<std::string>{"propulsion 0.000 rpm 100.0 100.0",
                                             "propulsion 1.000 rpm 110.0 110.0", "imu 1.000 11"}));
}

}  // namespace
}  // namespace iceload::live
