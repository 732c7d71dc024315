// opnavsim: synthetic images and navigation for spacecraft optical navigation.
#include <cstdio>
#include <exception>
#include <map>

#include "commands.hpp"
#include "opnavsim/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"opnavsim: synthetic image and sensor simulator for optical navigation"};
  app.set_version_flag("--version", std::string("opnavsim ") + OPNAVSIM_VERSION);
  app.require_subcommand(1);

  std::map<CLI::App*, opnavsim::tools::Action> actions;
  auto add = [&](opnavsim::tools::Action action) {
    actions[app.get_subcommands({}).back()] = std::move(action);
  };
  add(opnavsim::tools::add_ephem_command(app));
  add(opnavsim::tools::add_validate_command(app));
  add(opnavsim::tools::add_propagate_command(app));
  add(opnavsim::tools::add_generate_ephemeris_command(app));
  add(opnavsim::tools::add_render_command(app));
  add(opnavsim::tools::add_run_command(app));
  add(opnavsim::tools::add_monte_carlo_command(app));
  add(opnavsim::tools::add_nav_command(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints help and version itself (exit 0); a bad argument is bad input: exit 2.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    for (auto& [command, action] : actions) {
      if (command->parsed()) action();
    }
  } catch (const opnavsim::InputError& e) {
    std::fprintf(stderr, "opnavsim: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "opnavsim: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
