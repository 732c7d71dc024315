#include "sim/monte_carlo.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "opnavsim/error.hpp"
#include "sim/atomic_file.hpp"

namespace opnavsim::sim {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string run_directory_name(std::uint64_t run) {
  char name[32];
  std::snprintf(name, sizeof name, "%04llu", static_cast<unsigned long long>(run));
  return name;
}

std::string consistency_csv(const MonteCarloSummary& s) {
  std::ostringstream out;
  out.precision(15);
  out << "frame,epoch_tdb_s,runs,rms_position_error_km,rms_position_sigma_km,anees,anees_lower,"
         "anees_upper,anees_inside,nis_runs,anis,anis_dimension,anis_lower,anis_upper,"
         "anis_inside\n";
  for (const MonteCarloFrame& f : s.frames) {
    out << f.frame << ',' << f.epoch_tdb_s << ',' << f.nees.runs << ','
        << f.rms_position_error_m / 1e3 << ',' << f.rms_position_sigma_m / 1e3 << ','
        << f.nees.average << ',' << f.nees.bounds.lower << ',' << f.nees.bounds.upper << ','
        << (f.nees.bounds.contains(f.nees.average) ? 1 : 0) << ',' << f.nis.runs << ',';
    if (f.nis.runs > 0) {
      out << f.nis.average << ',' << f.nis.dimension << ',' << f.nis.bounds.lower << ','
          << f.nis.bounds.upper << ',' << (f.nis.bounds.contains(f.nis.average) ? 1 : 0);
    } else {
      out << "nan,0,nan,nan,0";
    }
    out << '\n';
  }
  return out.str();
}

json summary_json(const Scenario& scenario, const MonteCarloOptions& o,
                  const MonteCarloSummary& s) {
  const auto statistic = [](const nav::ConsistencyAccumulator::EpochStatistic& e) {
    return json{{"average", e.average},
                {"values", e.runs},
                {"interval", {e.bounds.lower, e.bounds.upper}},
                {"inside", e.runs > 0 && e.bounds.contains(e.average)}};
  };
  return json{{"scenario", scenario.name},
              {"seed", scenario.seed},
              {"first_run", o.first_run},
              {"runs", s.runs},
              {"confidence", o.confidence},
              {"frames", s.frames.size()},
              {"nees_fraction_of_frames_inside", s.nees_fraction_inside},
              {"nis_fraction_of_frames_inside", s.nis_fraction_inside},
              {"nis_all_updates", statistic(s.nis_overall)},
              {"rms_position_error_m", s.rms_position_error_m},
              {"rms_final_position_error_m", s.rms_final_position_error_m},
              {"measurements_accepted", s.measurements_accepted},
              {"measurements_rejected", s.measurements_rejected},
              {"frames_not_measured", s.not_measured},
              {"seconds", s.seconds}};
}

}  // namespace

MonteCarloSummary run_monte_carlo(const Scenario& scenario, const MonteCarloOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  if (o.runs < 0) throw InputError("--runs must be >= 1, got " + std::to_string(o.runs));
  if (o.first_run < 1) throw InputError("--first-run must be >= 1 (run 0 is the nominal run)");
  // Runs 1…monte_carlo.runs are the scenario's dispersed cases (FrameGenerator refuses others).
  const auto declared = static_cast<std::uint64_t>(std::max(0, scenario.monte_carlo.runs));
  if (declared < o.first_run) {
    throw InputError(scenario.file.string() + ": monte_carlo.runs is " + std::to_string(declared) +
                     ", so there is no run " + std::to_string(o.first_run) +
                     " (declare the runs in the scenario)");
  }
  const std::uint64_t available = declared - o.first_run + 1;
  if (static_cast<std::uint64_t>(o.runs) > available) {
    throw InputError("--runs " + std::to_string(o.runs) + " from run " +
                     std::to_string(o.first_run) + " goes past the scenario's monte_carlo.runs (" +
                     std::to_string(declared) + ")");
  }
  const int runs = o.runs > 0 ? o.runs : static_cast<int>(available);
  if (!(o.confidence > 0.0 && o.confidence < 1.0))
    throw InputError("Monte Carlo confidence must be in (0, 1)");

  MonteCarloSummary out;
  out.runs = runs;
  out.confidence = o.confidence;
  std::vector<FrameScore> first_frames;    // the frame list, from run first_run
  std::vector<double> error_sq, sigma_sq;  // per frame, summed over the runs
  std::optional<nav::ConsistencyAccumulator> nees, nis;
  double position_sq_sum = 0.0, final_sq_sum = 0.0;
  std::size_t position_frames = 0;
  for (int k = 0; k < runs; ++k) {
    const std::uint64_t run = o.first_run + static_cast<std::uint64_t>(k);
    ClosedLoopOptions c;
    c.out = o.out / "runs" / run_directory_name(run);
    c.frames = o.frames;
    c.jobs = o.jobs;
    c.run = run;
    c.log = nullptr;
    const ClosedLoopSummary r = run_closed_loop(scenario, c);
    if (k == 0) {
      first_frames = r.frame_scores;
      nees.emplace(static_cast<int>(first_frames.size()));
      nis.emplace(static_cast<int>(first_frames.size()));
      error_sq.assign(first_frames.size(), 0.0);
      sigma_sq.assign(first_frames.size(), 0.0);
    }
    // Every run has the scenario's schedule, so its frames line up with the first run's.
    if (r.frame_scores.size() != first_frames.size())
      throw InputError("Monte Carlo run " + std::to_string(run) + " scored " +
                       std::to_string(r.frame_scores.size()) + " frames, run " +
                       std::to_string(o.first_run) + " " + std::to_string(first_frames.size()));
    const std::size_t begin = first_frames.empty() ? 0 : first_frames.front().frame;
    for (const FrameScore& f : r.frame_scores) {
      nees->add(static_cast<int>(f.frame - begin), f.nees, 6);
      error_sq[f.frame - begin] += f.position_error_m * f.position_error_m;
      sigma_sq[f.frame - begin] += f.position_sigma_m * f.position_sigma_m;
    }
    for (const UpdateScore& u : r.update_scores)
      nis->add(static_cast<int>(u.frame - begin), u.nis, u.dimension);
    position_sq_sum += r.rms_position_error_m * r.rms_position_error_m *
                       static_cast<double>(r.frame_scores.size());
    position_frames += r.frame_scores.size();
    final_sq_sum += r.final_position_error_m * r.final_position_error_m;
    out.measurements_accepted += r.measurements_accepted;
    out.measurements_rejected += r.measurements_rejected;
    for (const auto& [reason, count] : r.not_measured)
      out.not_measured[reason] += count;
    if (o.log != nullptr) {
      std::fprintf(o.log,
                   "opnavsim monte-carlo: run %llu (%d/%d): ANEES %.2f, mean NIS %.2f, final "
                   "error %.3f km\n",
                   static_cast<unsigned long long>(run), k + 1, runs, r.anees, r.mean_nis,
                   r.final_position_error_m / 1e3);
      std::fflush(o.log);
    }
  }

  const auto nees_epochs = nees->perEpoch(o.confidence);
  const auto nis_epochs = nis->perEpoch(o.confidence);
  for (std::size_t i = 0; i < first_frames.size(); ++i)
    out.frames.push_back({first_frames[i].frame, first_frames[i].epoch_tdb_s, nees_epochs[i],
                          nis_epochs[i], std::sqrt(error_sq[i] / runs),
                          std::sqrt(sigma_sq[i] / runs)});
  out.nees_fraction_inside = nees->fractionInside(o.confidence);
  out.nis_fraction_inside = nis->fractionInside(o.confidence);
  out.nis_overall = nis->overall(o.confidence);
  if (position_frames > 0)
    out.rms_position_error_m = std::sqrt(position_sq_sum / static_cast<double>(position_frames));
  out.rms_final_position_error_m = std::sqrt(final_sq_sum / runs);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_text_atomically(o.out / "consistency.csv", consistency_csv(out));
  write_text_atomically(o.out / "summary.json", summary_json(scenario, o, out).dump(2) + "\n");
  return out;
}

std::string format_monte_carlo_summary(const MonteCarloSummary& s) {
  std::string reasons;
  for (const auto& [reason, count] : s.not_measured)
    reasons += "\n  not measured: " + std::to_string(count) + " × " + reason;
  char buffer[2048];
  std::snprintf(buffer, sizeof buffer,
                "runs: %d, frames: %zu; measurements accepted %zu, rejected by the gate %zu%s\n"
                "position error: RMS %.3f km over all frames, RMS final %.3f km\n"
                "ANEES (r, v) inside its %.0f%% interval at %.0f%% of the frames\n"
                "ANIS inside its interval at %.0f%% of the frames with updates; all updates: "
                "mean NIS %.2f, interval [%.2f, %.2f]\n"
                "time: %.1f s\n",
                s.runs, s.frames.size(), s.measurements_accepted, s.measurements_rejected,
                reasons.c_str(), s.rms_position_error_m / 1e3, s.rms_final_position_error_m / 1e3,
                100.0 * s.confidence, 100.0 * s.nees_fraction_inside, 100.0 * s.nis_fraction_inside,
                s.nis_overall.average, s.nis_overall.bounds.lower, s.nis_overall.bounds.upper,
                s.seconds);
  return buffer;
}

}  // namespace opnavsim::sim
