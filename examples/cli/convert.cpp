// SPDX-License-Identifier: MIT
// gapless convert IN.c3d OUT.c3d — read and write (Intel float), everything preserved.
#include <iostream>
#include <memory>

#include "checks.hpp"
#include "cli.hpp"

namespace gapless::cli {

void add_convert(CLI::App& app) {
  struct options {
    std::string in, out;
  };
  auto o = std::make_shared<options>();
  auto* sub = app.add_subcommand("convert", "Read a C3D file and write it again as Intel float C3D");
  sub->add_option("IN", o->in, "C3D file to read")->required();
  sub->add_option("OUT", o->out, "C3D file to write (never the input)")->required();
  sub->callback([o] {
    check_files({o->in}, {o->out});
    const auto rec = load(o->in);
    save(rec, o->in, o->out);
    std::cout << "wrote " << o->out << ": " << rec.points.markers() << " markers, " << rec.points.frames()
              << " frames at " << rec.points.rate() << " Hz\n";
  });
}

} // namespace gapless::cli
