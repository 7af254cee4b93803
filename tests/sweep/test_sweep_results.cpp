// Reading a sweep directory back: case statuses as an enum, parsed and printed in one place; each
// case's status from the files of DIR; a plan.json or metrics.json that cannot be read is an error
// naming the file. No case is run: the directories are written by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "iceload/estimator/error.hpp"
#include "iceload/scenarios/sweep.hpp"
#include "iceload/scenarios/sweep_results.hpp"
#include "support/cli.hpp"

namespace iceload::scenarios {
namespace {

namespace fs = std::filesystem;
using test::fresh_dir;
using test::read_file;
using test::write_file;

const std::string kBase =
    std::string(ICELOAD_SOURCE_DIR) + "/scenarios/library/open_water_calm_short.toml";

// The plan of a three-case sweep (no case run), written into `dir`.
SweepPlan write_plan(const fs::path& dir) {
  write_file(dir / "sweep.toml", "[sweep]\nname = \"r\"\nbase = \"" + kBase +
                                     "\"\nrepeat = 3\n[set]\nrun.duration = 20.0\n");
  const SweepPlan plan = parse_sweep(dir / "sweep.toml");
  write_sweep_plan(plan, dir / "out");
  return plan;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SweepStatus, PrintedAndParsedByOneTable) {
  for (CaseStatus s : {CaseStatus::ok, CaseStatus::failed, CaseStatus::missing})
    EXPECT_EQ(parse_case_status(to_string(s), "x"), s);
  EXPECT_EQ(to_string(CaseStatus::ok), "ok");
  EXPECT_EQ(to_string(CaseStatus::failed), "failed");
  EXPECT_EQ(to_string(CaseStatus::missing), "missing");
  // A bad status names where it was read and the statuses known.
  const std::string e = error_of([] { parse_case_status("done", "DIR/summary.csv:3"); });
  EXPECT_NE(e.find("DIR/summary.csv:3: unknown case status 'done'"), std::string::npos) << e;
  EXPECT_NE(e.find("ok, failed, missing"), std::string::npos) << e;
  EXPECT_THROW(parse_case_status("OK", "f"), InputError);  // exact spelling only
  EXPECT_THROW(parse_case_status("", "f"), InputError);
}

TEST(SweepStatus, FromTheFilesOfTheDirectory) {
  const fs::path dir = fresh_dir("status");
  write_plan(dir);
  const fs::path out = dir / "out";
  fs::create_directories(out / "cases" / "c0000");
  write_file(out / "cases" / "c0000" / "metrics.json", R"({"a": {"b": 1.5, "c": [2, 3]}})");
  fs::create_directories(out / "failed");
  write_file(out / "failed" / "c0001.txt", "it broke\n");
  const SweepResults r = collect_sweep(out);
  ASSERT_EQ(r.cases.size(), 3u);
  EXPECT_EQ(r.cases[0].status, CaseStatus::ok);
  EXPECT_EQ(r.cases[1].status, CaseStatus::failed);
  EXPECT_EQ(r.cases[1].error, "it broke");  // the trailing newline dropped
  EXPECT_EQ(r.cases[2].status, CaseStatus::missing);
  EXPECT_EQ(r.count(CaseStatus::ok), 1);
  EXPECT_EQ(r.count(CaseStatus::failed), 1);
  EXPECT_EQ(r.count(CaseStatus::missing), 1);
  EXPECT_EQ(r.metric_keys, (std::vector<std::string>{"a.b", "a.c.0", "a.c.1"}));
  EXPECT_EQ(r.metric(r.cases[0], "a.c.1"), 3.0);
  EXPECT_TRUE(std::isnan(r.metric(r.cases[1], "a.b")));
  write_summary_csv(r, out / "summary.csv");
  EXPECT_EQ(read_file(out / "summary.csv"),
            "id,status,repeat,seed,a.b,a.c.0,a.c.1,error\n"
            "c0000,ok,0,11,1.5,2,3,\n"
            "c0001,failed,1,12,,,,it broke\n"
            "c0002,missing,2,13,,,,\n");
}

TEST(SweepStatus, UnreadableFilesAreErrorsNamingThem) {
  const fs::path dir = fresh_dir("unreadable");
  const SweepPlan plan = write_plan(dir);
  const fs::path out = dir / "out";
  // A metrics.json that is not JSON.
  fs::create_directories(out / "cases" / "c0002");
  write_file(out / "cases" / "c0002" / "metrics.json", "{\"a\": ");
  std::string e = error_of([&] { collect_sweep(out); });
  EXPECT_NE(e.find((out / "cases" / "c0002" / "metrics.json").string() + ": "), std::string::npos)
      << e;
  // A plan.json that is not JSON: refused by the merge and by a new run into DIR, with or
  // without cases (it was not written by a sweep).
  for (bool with_cases : {true, false}) {
    if (!with_cases) fs::remove_all(out / "cases");
    write_file(out / "plan.json", "{\"name\": ");
    e = error_of([&] { collect_sweep(out); });
    EXPECT_NE(e.find((out / "plan.json").string() + ": "), std::string::npos) << e;
    e = error_of([&] { write_sweep_plan(plan, out); });
    EXPECT_NE(e.find((out / "plan.json").string() + ": not a sweep plan"), std::string::npos) << e;
    EXPECT_EQ(read_file(out / "plan.json"), "{\"name\": ");  // left as it was
  }
}

// Found by fuzzing (tests/fuzz, sweep_plan): a plan.json of the wrong shape escaped as nlohmann's
// exceptions, and levels outside their axis indexed past the labels in summary.csv and the report.
TEST(SweepStatus, PlanOfTheWrongShapeIsAnErrorNamingIt) {
  const fs::path out = fresh_dir("plan_shape");
  const std::string good =
      R"({"name": "r", "repeat": 1, "base_seed": 0, "axes": [{"key": "ice.thickness_mean", )"
      R"("line": 3, "labels": ["0.5", "1"], "numeric": [0.5, 1.0]}], "cases": [)"
      R"({"id": "c0000", "levels": [0], "repeat": 0, "seed": 0}, )"
      R"({"id": "c0001", "levels": [1], "repeat": 0, "seed": 0}]})";
  write_file(out / "plan.json", good);
  const SweepResults r = collect_sweep(out);
  ASSERT_EQ(r.cases.size(), 2u);
  EXPECT_EQ(r.cases[1].levels, (std::vector<int>{1}));
  write_summary_csv(r, out / "summary.csv");
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  const std::vector<std::pair<std::string, std::string>> bad{
      {R"("levels": [0])", R"("lelves": [0])"},     // the fuzzer's input: a key missing
      {R"("levels": [1])", R"("levels": [2])"},     // past the axis's values
      {R"("levels": [1])", R"("levels": [-1])"},    //
      {R"("levels": [1])", R"("levels": [1, 0])"},  // more levels than axes
      {R"("levels": [1])", R"("levels": ["1"])"},   // not a number
      {R"("repeat": 1,)", R"("repeat": 1e300,)"},   // not an int (undefined behaviour before)
      {R"("seed": 0})", R"("seed": -1})"},          // not a seed
      {R"("id": "c0000")", R"("id": "../c0000")"},  // not a name of DIR/cases/
      {R"("numeric": [0.5, 1.0])", R"("numeric": [0.5])"}};
  for (const auto& [from, to] : bad) {
    write_file(out / "plan.json", replace(from, to));
    const std::string e = error_of([&] { collect_sweep(out); });
    EXPECT_EQ(e.rfind((out / "plan.json").string() + ": ", 0), 0u) << to << ": " << e;
  }
}

}  // namespace
}  // namespace iceload::scenarios
