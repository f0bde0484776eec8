// SPDX-License-Identifier: MIT
// gapless — command-line front end of the gapless library.
#include <exception>
#include <iostream>

#include "cli.hpp"

int main(int argc, char** argv) {
  CLI::App app{"gapless: repair optical motion-capture recordings and splice signs into sentences (C3D in, C3D out)", "gapless"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "gapless 0.1.0");
  gapless::cli::add_info(app);
  gapless::cli::add_convert(app);
  gapless::cli::add_fill(app);
  gapless::cli::add_filter(app);
  gapless::cli::add_clean(app);
  gapless::cli::add_segment(app);
  gapless::cli::add_splice(app);
  gapless::cli::add_compare(app);
  gapless::cli::add_synth(app);
  gapless::cli::add_demo(app);
  gapless::cli::add_plot(app);
  gapless::cli::add_view(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "gapless: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
