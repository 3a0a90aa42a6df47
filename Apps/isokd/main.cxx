// isokd: render, measure and verify iso-surfaces of volume files from the command line.
// Errors (bad files, bad options, bad volumes) end with one line on stderr and exit status 1.
#include "Commands.h"

#include "isokd/Volume.h"

#include <CLI/CLI.hpp>
#include <vtkLogger.h>

#include <iostream>

int main(int argc, char** argv)
{
  CLI::App app{ "IsoKD: CPU iso-surface ray casting with exact trilinear intersection and min/max kD-trees.\n"
                "Run 'isokd <command> --help' for the options of each command." };
  app.require_subcommand(1);
  app.fallthrough(); // --verbose also after the command's name
  // VTK's log (reader and pipeline errors) stays off the terminal: the tool reports VTK's reason
  // in its own one-line error. --verbose shows it as it happens.
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  app.add_flag_callback(
    "--verbose", [] { vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_WARNING); },
    "print VTK's own log messages (e.g. a reader's errors) as they happen");
  isokd::cli::addRenderCommand(app);
  isokd::cli::addStatsCommand(app);
  isokd::cli::addVerifyCommand(app);
  isokd::cli::addGenerateCommand(app);
  isokd::cli::addPickCommand(app);
  try
  {
    app.parse(argc, argv);
  }
  catch (const CLI::CallForHelp& e)
  {
    return app.exit(e);
  }
  catch (const CLI::CallForAllHelp& e)
  {
    return app.exit(e);
  }
  catch (const CLI::RuntimeError& e)
  {
    return e.get_exit_code(); // a command that already reported its outcome
  }
  catch (const CLI::ParseError& e)
  {
    std::cerr << "isokd: error: " << e.what() << " (see --help)\n";
    return 1;
  }
  catch (const isokd::InvalidInput& e)
  {
    std::cerr << "isokd: error: " << e.what() << "\n";
    return 1;
  }
  catch (const std::exception& e)
  {
    std::cerr << "isokd: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
