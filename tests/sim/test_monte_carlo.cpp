// opnavsim monte-carlo on the small closed loop (tests/sim/fixtures/closed_loop_moon.yaml): the
// per-frame ANEES and ANIS against the values each run wrote in its own estimates.csv, their
// intervals against the χ² quantiles of N·n degrees of freedom, each run against a standalone
// closed-loop run with the same run number (same bits, another thread count), and bad input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "opnavsim/error.hpp"
#include "sim/closed_loop.hpp"
#include "sim/monte_carlo.hpp"
#include "sim/nav/consistency.hpp"
#include "sim/scenario.hpp"
#include "support/csv_rows.hpp"
#include "support/data_files.hpp"

namespace opnavsim::sim {
namespace {

namespace fs = std::filesystem;
const fs::path kScenario =
    fs::path(OPNAVSIM_SOURCE_DIR) / "tests/sim/fixtures/closed_loop_moon.yaml";
constexpr int kRuns = 4;

class ClosedLoopMonteCarlo : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!fs::exists(test::de405_file())) return;
    root_ = fs::path(::testing::TempDir()) / ("monte_carlo_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    try {
      scenario_ = std::make_unique<Scenario>(load_scenario(kScenario));
      // The fixture's truth, dispersed as a scenario's monte_carlo block would.
      scenario_->monte_carlo.runs = 6;
      scenario_->monte_carlo.initial_position_sigma_m = 1000.0;
      scenario_->monte_carlo.initial_velocity_sigma_m_s = 0.1;
      MonteCarloOptions o;
      o.out = root_ / "mc";
      o.runs = kRuns;
      o.first_run = 2;
      o.jobs = 2;
      o.log = nullptr;
      summary_ = run_monte_carlo(*scenario_, o);
    } catch (const std::exception& e) {
      setup_error_ = e.what();
    }
  }
  static void TearDownTestSuite() {
    if (!root_.empty()) fs::remove_all(root_);
    scenario_.reset();
  }
  void SetUp() override {
    if (!setup_error_.empty()) FAIL() << setup_error_;
    if (!scenario_) GTEST_SKIP() << "de405.bin absent (run tools/setup.sh)";
  }
  static inline fs::path root_;
  static inline std::unique_ptr<Scenario> scenario_;
  static inline MonteCarloSummary summary_;
  static inline std::string setup_error_;
};

TEST_F(ClosedLoopMonteCarlo, AveragesTheRunsFrameByFrame) {
  const auto rows = test::read_csv(root_ / "mc/consistency.csv");
  ASSERT_EQ(rows.size(), 7u);  // a frame every 600 s over 3600 s
  std::vector<std::vector<test::CsvRow>> runs;
  for (int r = 2; r < 2 + kRuns; ++r) {
    char name[8];
    std::snprintf(name, sizeof name, "%04d", r);
    runs.push_back(test::read_csv(root_ / "mc/runs" / name / "estimates.csv"));
    ASSERT_EQ(runs.back().size(), 7u) << "run " << r;  // one target: a row per frame
  }
  const nav::Chi2Interval nees_interval = nav::chiSquaredInterval(6.0 * kRuns, 0.95, kRuns);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    double nees = 0.0, nis = 0.0, error_sq = 0.0, sigma_sq = 0.0;
    int updates = 0;
    for (const auto& run : runs) {
      nees += run[k].number("nees");
      for (const char* axis : {"x", "y", "z"}) {
        const double d = run[k].number(std::string("est_") + axis + "_km") -
                         run[k].number(std::string("truth_") + axis + "_km");
        const double sigma = run[k].number(std::string("sigma_") + axis + "_km");
        error_sq += d * d;
        sigma_sq += sigma * sigma;
      }
      if (run[k].field.at("status") == "accepted") {
        nis += run[k].number("nis");
        ++updates;
      }
    }
    const test::CsvRow& row = rows[k];
    EXPECT_EQ(row.number("runs"), kRuns);
    EXPECT_NEAR(row.number("anees"), nees / kRuns, 1e-12 * nees / kRuns) << "frame " << k;
    // estimates.csv carries 15 figures of km-sized numbers: the difference keeps ~1e-9 km.
    EXPECT_NEAR(row.number("rms_position_error_km"), std::sqrt(error_sq / kRuns), 1e-8);
    EXPECT_NEAR(row.number("rms_position_sigma_km"), std::sqrt(sigma_sq / kRuns), 1e-9);
    EXPECT_NEAR(row.number("anees_lower"), nees_interval.lower, 1e-12);
    EXPECT_NEAR(row.number("anees_upper"), nees_interval.upper, 1e-12);
    ASSERT_EQ(row.number("nis_runs"), updates) << "frame " << k;
    if (updates > 0) {
      EXPECT_NEAR(row.number("anis"), nis / updates, 1e-12 * nis / updates) << "frame " << k;
      EXPECT_NEAR(row.number("anis_lower"), nav::chiSquaredQuantile(3.0 * updates, 0.025) / updates,
                  1e-12);
    }
  }
  const auto j = nlohmann::json::parse(test::file_bytes(root_ / "mc/summary.json"));
  EXPECT_EQ(j.at("runs").get<int>(), kRuns);
  EXPECT_EQ(j.at("first_run").get<int>(), 2);
  std::printf(
      "Monte Carlo, %d runs: ANEES inside at %.0f%% of frames, all-update NIS %.2f [%.2f, "
      "%.2f]\n",
      kRuns, 100.0 * summary_.nees_fraction_inside, summary_.nis_overall.average,
      summary_.nis_overall.bounds.lower, summary_.nis_overall.bounds.upper);
}

// Run r of the Monte Carlo is `opnavsim run --run r`, bit for bit (here on one thread against
// the Monte Carlo's two).
TEST_F(ClosedLoopMonteCarlo, EachRunIsTheClosedLoopRunOfThatNumber) {
  ClosedLoopOptions o;
  o.out = root_ / "single";
  o.run = 3;
  o.jobs = 1;
  o.log = nullptr;
  run_closed_loop(*scenario_, o);
  EXPECT_EQ(test::file_bytes(root_ / "single/estimates.csv"),
            test::file_bytes(root_ / "mc/runs/0003/estimates.csv"));
}

TEST_F(ClosedLoopMonteCarlo, RunsOutsideTheScenarioAreErrorsAndNothingIsWritten) {
  MonteCarloOptions o;
  o.out = root_ / "none";
  o.log = nullptr;
  const auto refused = [&](const Scenario& s, const char* expected) {
    try {
      run_monte_carlo(s, o);
      ADD_FAILURE() << "expected an InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(o.out));
  };
  Scenario none = *scenario_;
  none.monte_carlo.runs = 0;  // the fixture as shipped: no monte_carlo block
  refused(none, "monte_carlo.runs is 0");
  o.runs = 6;
  o.first_run = 2;  // runs 2…7 of 6
  refused(*scenario_, "goes past");
  o.first_run = 0;  // run 0 is the nominal run, not a dispersed one
  refused(*scenario_, "--first-run");
}

}  // namespace
}  // namespace opnavsim::sim
