#pragma once
// Each subcommand registers itself on the application and returns the action to run when it is
// chosen. Actions throw opnavsim::InputError for bad input (exit 2).

#include <CLI/CLI.hpp>
#include <functional>

namespace opnavsim::tools {

using Action = std::function<void()>;

Action add_ephem_command(CLI::App& app);
Action add_validate_command(CLI::App& app);
Action add_propagate_command(CLI::App& app);
Action add_generate_ephemeris_command(CLI::App& app);
Action add_render_command(CLI::App& app);
Action add_run_command(CLI::App& app);
Action add_monte_carlo_command(CLI::App& app);
Action add_nav_command(CLI::App& app);

}  // namespace opnavsim::tools
