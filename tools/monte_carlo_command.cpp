// opnavsim monte-carlo: runs 1…N of the closed loop and the filter's consistency across them.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "sim/monte_carlo.hpp"
#include "sim/scenario.hpp"

namespace opnavsim::tools {

namespace {
struct MonteCarloArguments {
  std::string scenario, out, frames;
  int jobs = 0;
  int runs = 0;
  std::uint64_t first_run = 1;
  bool quiet = false;
};
}  // namespace

Action add_monte_carlo_command(CLI::App& app) {
  auto a = std::make_shared<MonteCarloArguments>();
  CLI::App* cmd = app.add_subcommand(
      "monte-carlo",
      "Closed-loop Monte Carlo: runs 1..N, ANEES and ANIS across them per frame; "
      "consistency.csv, summary.json");
  cmd->add_option("SCENARIO", a->scenario, "Scenario YAML file")->required();
  cmd->add_option("--out", a->out, "Output directory")->required();
  cmd->add_option("--runs", a->runs,
                  "Number of runs (default: up to the scenario's monte_carlo.runs)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--first-run", a->first_run, "First run (default 1; run 0 is the nominal run)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--frames", a->frames, "Frames A:B (A ≤ k < B; 'A:', ':B' or one frame 'A')");
  cmd->add_option("--jobs", a->jobs, "Frames rendered at once (default: all cores)");
  cmd->add_flag("--quiet", a->quiet, "No per-run log lines");
  return [a] {
    const sim::Scenario scenario = sim::load_scenario(a->scenario);
    sim::MonteCarloOptions o;
    o.out = a->out;
    if (!a->frames.empty()) o.frames = sim::parse_frame_range(a->frames);
    o.jobs = a->jobs;
    o.runs = a->runs;
    o.first_run = a->first_run;
    o.log = a->quiet ? nullptr : stderr;
    const sim::MonteCarloSummary s = sim::run_monte_carlo(scenario, o);
    std::printf("%s (runs %llu-%llu) -> %s\n%s", scenario.name.c_str(),
                static_cast<unsigned long long>(a->first_run),
                static_cast<unsigned long long>(a->first_run + s.runs - 1), a->out.c_str(),
                sim::format_monte_carlo_summary(s).c_str());
  };
}

}  // namespace opnavsim::tools
