#pragma once
// The closed-loop run (`opnavsim run`): truth → images → navigation pipeline → filter.
//
//   FrameGenerator (truth trajectory, attitude, render, stars, detector)      parallel over frames
//     → per frame, for each target body: the prior from the filter's prediction, the onboard
//       ephemeris and a star-tracker attitude (truth attitude + seeded knowledge error)
//     → nav::runNavigation (expected appearance, limb, fit, horizon OPNAV)     in frame order
//     → NavMeasurement (camera-frame fix to ICRF, attitude knowledge in R)
//     → EKF or UKF update (χ² gate)
//
// The navigation side sees only what a spacecraft has: the digitised image, the camera model,
// the onboard ephemeris and force model, its own estimate and the star-tracker attitude. Truth
// is read only to score the estimate (estimates.csv, summary.json). The initial estimate is the
// truth initial state plus an error drawn from P0 with the scenario's seed (standard Monte Carlo
// practice), so NEES tests the filter's covariance.
//
//   DIR/estimates.csv   a row per frame and target: epoch, truth, estimate, 1σ, residual, NIS
//   DIR/summary.json    RMS and final errors, NEES statistics, frames processed and rejected
//
// Both files are written to temporary names and renamed; memory stays flat with the frame count
// (at most `jobs` frames in flight).

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "sim/image_set.hpp"
#include "sim/scenario.hpp"

namespace opnavsim::sim {

struct ClosedLoopOptions {
  std::filesystem::path out;
  FrameRange frames;
  int jobs = 0;             // frames rendered at once; 0: TBB's default concurrency
  std::uint64_t run = 0;    // Monte Carlo run (0: nominal); seeds the dispersions and the errors
  std::FILE* log = stderr;  // one line per frame; none when null
};

// One frame's score and one accepted update's, for Monte Carlo aggregation (monte_carlo.hpp).
struct FrameScore {
  std::size_t frame = 0;
  double epoch_tdb_s = 0.0;
  double nees = 0.0;  // (r, v), after the frame's updates
  double position_error_m = 0.0;
  double position_sigma_m = 0.0;  // sqrt(trace P_rr)
};
struct UpdateScore {
  std::size_t frame = 0;
  double nis = 0.0;
  int dimension = 0;
};

struct ClosedLoopSummary {
  std::size_t frames = 0;
  std::size_t measurements_accepted = 0;
  std::size_t measurements_rejected = 0;            // by the χ² gate
  std::map<std::string, std::size_t> not_measured;  // reason → count (pipeline refusals)
  double rms_position_error_m = 0.0;                // over the frames, after each frame's updates
  double rms_velocity_error_m_s = 0.0;
  double final_position_error_m = 0.0;
  double final_velocity_error_m_s = 0.0;
  double final_position_sigma_m = 0.0;          // sqrt(trace P_rr)
  double anees = 0.0;                           // mean NEES of (r, v) over the frames
  double anees_lower = 0.0, anees_upper = 0.0;  // 95% χ² interval of that mean
  double mean_nis = 0.0;                        // over the accepted updates
  // The innovations of a consistent filter are white, so the sum of one run's NIS is
  // χ²(Σ update dimensions): unlike the ANEES interval (one trajectory's errors are correlated
  // from frame to frame), this interval is exact in a single run (Bar-Shalom, Li & Kirubarajan
  // 2001, §5.4.2, the time-average NIS test).
  std::size_t nis_dimension = 0;            // Σ of the accepted updates' dimensions
  double nis_lower = 0.0, nis_upper = 0.0;  // 95% χ² interval of mean_nis
  double seconds = 0.0;
  std::vector<FrameScore> frame_scores;    // in frame order (a few bytes a frame)
  std::vector<UpdateScore> update_scores;  // the accepted updates, in order
};

// Throws InputError (before anything is written) for a bad range, a scenario without a
// navigation-capable camera, or data the frame generator cannot load.
ClosedLoopSummary run_closed_loop(const Scenario& scenario, const ClosedLoopOptions& options);

// A few lines for the terminal.
std::string format_summary(const ClosedLoopSummary& summary);

}  // namespace opnavsim::sim
