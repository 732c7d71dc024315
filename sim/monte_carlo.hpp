#pragma once
// Closed-loop Monte Carlo (`opnavsim monte-carlo`): runs 1…N of a scenario, each a closed loop
// (closed_loop.hpp) with its own dispersed truth (monte_carlo.dispersions), initial estimate
// error drawn from P0, star-tracker errors and image noise, all seeded by (seed, run); then the
// filter's consistency across the runs at every frame (Bar-Shalom, Li & Kirubarajan 2001,
// §5.4.2): N · ANEES_k ~ χ²(6 N) for the (r, v) error and N · ANIS_k ~ χ²(Σ dimensions) for the
// accepted updates, when the covariance is true. Across runs these intervals are exact; a single
// run's time average (ClosedLoopSummary) is exact only for NIS.
//
//   DIR/runs/NNNN/estimates.csv, summary.json   each run, as `opnavsim run --run NNNN` writes it
//   DIR/consistency.csv                         a row per frame: ANEES and ANIS with intervals
//   DIR/summary.json                            the fractions of frames inside, errors, counts
//
// Run r is bit-identical to `opnavsim run --run r` whatever the thread count.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "sim/closed_loop.hpp"
#include "sim/image_set.hpp"
#include "sim/nav/consistency.hpp"
#include "sim/scenario.hpp"

namespace opnavsim::sim {

struct MonteCarloOptions {
  std::filesystem::path out;
  FrameRange frames;
  int jobs = 0;                 // frames rendered at once in each run; 0: TBB's default
  std::uint64_t first_run = 1;  // runs first_run … first_run + runs − 1 (0 is the nominal run)
  int runs = 0;  // 0: all the scenario's runs from first_run (it declares monte_carlo.runs)
  double confidence = 0.95;  // of the χ² intervals
  std::FILE* log = stderr;   // one line per run; none when null
};

struct MonteCarloFrame {
  std::size_t frame = 0;
  double epoch_tdb_s = 0.0;
  nav::ConsistencyAccumulator::EpochStatistic nees;  // over the runs, (r, v)
  nav::ConsistencyAccumulator::EpochStatistic nis;   // the runs' accepted updates (may be none)
  // The classic Monte Carlo plot: the position error's RMS over the runs against the filter's
  // own RMS 1σ, sqrt(mean trace P_rr); they agree for a true covariance.
  double rms_position_error_m = 0.0;
  double rms_position_sigma_m = 0.0;
};

struct MonteCarloSummary {
  int runs = 0;
  double confidence = 0.95;
  std::vector<MonteCarloFrame> frames;
  double nees_fraction_inside = 0.0;  // of the frames; ≈ confidence for a consistent filter
  double nis_fraction_inside = 0.0;   // of the frames with updates
  // All accepted updates of all runs: independent for a consistent filter, so this interval is
  // exact (the NEES of one run's frames are correlated and get no such pooled test).
  nav::ConsistencyAccumulator::EpochStatistic nis_overall;
  double rms_position_error_m = 0.0;  // over all runs and frames
  double rms_final_position_error_m = 0.0;
  std::size_t measurements_accepted = 0, measurements_rejected = 0;
  std::map<std::string, std::size_t> not_measured;
  double seconds = 0.0;
};

// Throws InputError before anything is written for a bad frame range, runs outside
// 1…monte_carlo.runs, or a scenario the closed loop refuses.
MonteCarloSummary run_monte_carlo(const Scenario& scenario, const MonteCarloOptions& options);

std::string format_monte_carlo_summary(const MonteCarloSummary& summary);

}  // namespace opnavsim::sim
