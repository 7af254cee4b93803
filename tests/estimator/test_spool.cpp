// The smoothers' disk-backed history (spool.hpp): records read back exactly, in any order, across
// blocks; the newest record writable; nothing left in the temporary directory; a clear error when
// the temporary directory is unusable. And the load filter's RTS pass over a history of several
// blocks against a plain in-memory RTS pass written here.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>

#include "iceload/estimator/load_filter.hpp"
#include "iceload/estimator/spool.hpp"
#include "iceload/rundir/error.hpp"

namespace iceload {
namespace {

struct Record {
  long k = 0;
  Eigen::Matrix<double, 15, 15> P = Eigen::Matrix<double, 15, 15>::Zero();
  Vec4 v = Vec4::Zero();
};

Record make(long k) {
  Record r;
  r.k = k;
  r.P.setConstant(0.5 * static_cast<double>(k));
  r.v = Vec4(static_cast<double>(k), -1.0, 2.0, 3.0);
  return r;
}

// TMPDIR pointed at a fresh directory for the test's lifetime.
class ScopedTmpdir {
 public:
  explicit ScopedTmpdir(const std::filesystem::path& dir) : dir_(dir) {
    if (const char* old = std::getenv("TMPDIR")) old_ = old;
    setenv("TMPDIR", dir.c_str(), 1);
  }
  ~ScopedTmpdir() {
    if (old_.empty()) {
      unsetenv("TMPDIR");
    } else {
      setenv("TMPDIR", old_.c_str(), 1);
    }
  }

 private:
  std::filesystem::path dir_;
  std::string old_;
};

TEST(Spool, RecordsReadBackInAnyOrderAcrossBlocks) {
  Spool<Record> s(7);  // 7 records per block: 1000 records are 143 blocks
  for (long k = 0; k < 1000; ++k)
    s.push_back(make(k));
  ASSERT_EQ(s.size(), 1000u);
  for (long k = 0; k < 1000; ++k)
    ASSERT_EQ(s[static_cast<size_t>(k)].k, k);
  for (long k = 1000; k-- > 0;) {
    const Record& r = s[static_cast<size_t>(k)];
    ASSERT_EQ(r.k, k);
    ASSERT_EQ(r.P(14, 3), 0.5 * static_cast<double>(k));
    ASSERT_EQ(r.v(0), static_cast<double>(k));
  }
  std::mt19937 rng(7);
  std::uniform_int_distribution<long> pick(0, 999);
  for (int i = 0; i < 2000; ++i) {
    const long k = pick(rng);
    ASSERT_EQ(s[static_cast<size_t>(k)].k, k);
  }
}

TEST(Spool, NewestRecordIsWritableAndKeptWhenFlushed) {
  Spool<Record> s(4);
  for (long k = 0; k < 10; ++k) {
    s.push_back(make(k));
    s.back().v(1) = 100.0 + static_cast<double>(k);  // a correction after the push
  }
  for (long k = 0; k < 10; ++k)
    EXPECT_EQ(s[static_cast<size_t>(k)].v(1), 100.0 + static_cast<double>(k));
  s.clear();
  EXPECT_TRUE(s.empty());
  for (long k = 0; k < 9; ++k)
    s.push_back(make(2 * k));
  for (long k = 0; k < 9; ++k)
    EXPECT_EQ(s[static_cast<size_t>(k)].k, 2 * k);
}

TEST(Spool, ReversedSpoolIsIndexedInTimeOrder) {
  ReversedSpool<Record> r;
  for (long k = 5; k-- > 0;)
    r.push_front(make(k));
  ASSERT_EQ(r.size(), 5u);
  for (long k = 0; k < 5; ++k)
    EXPECT_EQ(r[static_cast<size_t>(k)].k, k);
}

TEST(Spool, LeavesNothingInTheTemporaryDirectory) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("iceload-spool-test-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  {
    ScopedTmpdir tmp(dir);
    Spool<Record> s(3);
    for (long k = 0; k < 100; ++k)
      s.push_back(make(k));
    EXPECT_EQ(s[50].k, 50);
    EXPECT_TRUE(std::filesystem::is_empty(dir)) << "the spool's file has a name";
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  std::filesystem::remove_all(dir);
}

TEST(Spool, AnUnusableTemporaryDirectoryIsAClearError) {
  const std::filesystem::path missing = "/nonexistent/iceload-tmp";
  ScopedTmpdir tmp(missing);
  Spool<Record> s(2);
  s.push_back(make(0));
  s.push_back(make(1));  // in memory still: a short history never touches the disk
  try {
    s.push_back(make(2));
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/iceload-tmp"), std::string::npos)
        << e.what();
  }
}

// The load filter's smoother over 30 000 epochs (four DoFs: 5.8 MB of history, six 1 MiB blocks)
// against the same RTS recursion on vectors in memory: equal to the last bit (the same arithmetic
// in the same order), so spooling changes nothing.
TEST(Spool, LoadFilterSmootherEqualsAnInMemoryPass) {
  const std::array<bool, 6> dofs{true, true, false, true, false, true};
  LoadFilter f(2.0, dofs);
  f.keep_history(true);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  const int n = 30000;
  const double dt = 0.01, wc = 2.0 * kPi * 2.0;
  std::vector<Vec6> r(n), var(n);
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    for (int i = 0; i < 6; ++i) {
      var[k](i) = (1.0 + 0.3 * i) * (1.0 + 0.5 * std::sin(0.01 * k));
      r[k](i) = 10.0 * std::sin(0.3 * t + i) + std::sqrt(var[k](i)) * noise(rng);
    }
    f.update(k == 0 ? 0.0 : dt, r[k], var[k]);
  }
  const ReversedSpool<LoadFilter::Smoothed> s = f.smooth();
  ASSERT_EQ(s.size(), static_cast<size_t>(n));
  for (int i = 0; i < 6; ++i) {
    if (!dofs[i]) {
      EXPECT_TRUE(std::isnan(s[0].load(i)));
      continue;
    }
    // The causal filter (load_filter.cpp's recursion) kept in memory.
    std::vector<Vec2> x(n);
    std::vector<Eigen::Matrix2d> P(n);
    std::vector<double> q(n, 0.0);
    Eigen::Matrix2d Phi;
    Phi << 1.0, dt, 0.0, 1.0;
    auto Q = [&](double qk) {
      Eigen::Matrix2d m;
      m << qk * dt * dt * dt / 3.0, qk * dt * dt / 2.0, qk * dt * dt / 2.0, qk * dt;
      return m;
    };
    x[0] = Vec2(r[0](i), 0.0);
    P[0] << var[0](i), 0.0, 0.0, var[0](i) * wc * wc;
    for (int k = 1; k < n; ++k) {
      q[k] = wc * wc * wc * wc * var[k](i) * dt;
      x[k] = Phi * x[k - 1];
      P[k] = Phi * P[k - 1] * Phi.transpose() + Q(q[k]);
      const double S = P[k](0, 0) + var[k](i);
      const Vec2 K = P[k].col(0) / S;
      x[k] += K * (r[k](i) - x[k](0));
      P[k] -= K * P[k].row(0);
      P[k] = (0.5 * (P[k] + P[k].transpose())).eval();
    }
    // Backward.
    Vec2 xs = x[n - 1];
    Eigen::Matrix2d Ps = P[n - 1];
    ASSERT_EQ(s[n - 1].load(i), xs(0));
    for (int k = n - 1; k-- > 0;) {
      const Vec2 x_p = Phi * x[k];
      const Eigen::Matrix2d P_p = Phi * P[k] * Phi.transpose() + Q(q[k + 1]);
      const Eigen::Matrix2d C = P[k] * Phi.transpose() * P_p.inverse();
      xs = x[k] + C * (xs - x_p);
      Ps = P[k] + C * (Ps - P_p) * C.transpose();
      ASSERT_EQ(s[static_cast<size_t>(k)].load(i), xs(0)) << "DoF " << i << " epoch " << k;
      ASSERT_EQ(s[static_cast<size_t>(k)].sigma(i), std::sqrt(std::max(0.0, Ps(0, 0))));
      ASSERT_EQ(s[static_cast<size_t>(k)].causal_sigma(i), std::sqrt(P[k](0, 0)));
    }
  }
}

}  // namespace
}  // namespace iceload
