// SPDX-License-Identifier: MIT
// The granulartriax command-line tool: one subcommand per file, exit status 0 only on success.
#include "tool_support.hpp"

#include <granulartriax/core/version.hpp>

#include <exception>
#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  using namespace granulartriax;
  CLI::App app{
      "granulartriax " + std::string(version_string) +
      ": DEM triaxial tests of granular assemblies (run, paper, study) and their analysis (strain, pressure, "
      "report). "
      "Exit status: 0 on success, 1 when a file or its content is at fault, 2 for a bad command line, "
      "128 + the signal when SIGINT or SIGTERM stopped a run (after writing a checkpoint to resume from)."};
  app.name("granulartriax");
  app.set_version_flag("--version", std::string(version_string));
  app.require_subcommand(1);
  std::vector<tool::command> commands;
  commands.push_back(tool::add_run_command(app));
  commands.push_back(tool::add_paper_command(app));
  commands.push_back(tool::add_study_command(app));
#ifdef GRANULARTRIAX_HAS_CGAL
  commands.push_back(tool::add_strain_command(app));
#endif
  commands.push_back(tool::add_pressure_command(app));
#ifdef GRANULARTRIAX_HAS_CGAL
  commands.push_back(tool::add_report_command(app));
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = app.exit(e);
    return status == 0 ? 0 : 2;
  }
  for (const auto& c : commands) {
    if (!c.app->parsed()) continue;
    const std::string who = "granulartriax " + c.app->get_name();
    try {
      c.run(std::cout);
      std::cout.flush();
      if (!std::cout) {
        std::cerr << who << ": error: writing the report to the standard output failed\n";
        return 1;
      }
      return 0;
    } catch (const tool::interrupted& e) {
      std::cerr << who << ": " << e.what() << "\n";
      return e.status;
    } catch (const tool::usage_error& e) {
      std::cerr << who << ": " << e.what() << "\nRun with --help for more information.\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << who << ": error: " << e.what() << "\n";
      return 1;
    }
  }
  return 2;  // unreachable: require_subcommand(1)
}
