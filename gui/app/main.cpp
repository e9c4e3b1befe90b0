// `traverse`: with a subcommand it runs headless (gui/cli); otherwise it opens the window
// with the files given on the command line.
#include <iostream>
#include <string>
#include <vector>

#include "cli/Cli.hpp"
#ifdef TRAVERSE_WITH_GUI
#include "window/Window.hpp"
#endif

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (traverse::cli::wantsCli(args)) return traverse::cli::run(args, std::cout, std::cerr);
#ifdef TRAVERSE_WITH_GUI
  return traverse::gui::runWindow(argc, argv);
#else
  std::cerr << "traverse: this build has no window; see 'traverse --help'\n";
  return 2;
#endif
}
