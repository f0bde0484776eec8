// SPDX-License-Identifier: MIT
#pragma once
// The command line shared by the accuracy programs (gapless-fill-accuracy,
// gapless-transition-accuracy): DATA_DIR [--trials N] [--seed S] [--files A,B] [--LIST a,b] [--csv].

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "common/split.hpp"

namespace gapless::examples {

struct accuracy_args {
  std::filesystem::path dir;
  int trials = 20;
  unsigned seed = 1;
  bool csv = false;
  std::vector<std::string> chosen; ///< the methods or policies to run; empty = all
  std::vector<std::string> files;  ///< recordings in `dir`
};

/// Parses the command line into `args` (whose `files` hold the defaults); `list_option` is the
/// flag that names what to run ("--methods", "--policies"). Returns an exit status when the
/// program should stop (help: 0, bad usage: 2), nothing when it should run.
inline std::optional<int> parse_accuracy_args(int argc, char** argv, const char* usage, const std::string& list_option,
                                              accuracy_args& args) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::cerr << usage;
    return argc < 2 ? 2 : 0;
  }
  args.dir = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--trials" && i + 1 < argc) args.trials = std::atoi(argv[++i]);
    else if (a == "--seed" && i + 1 < argc) args.seed = static_cast<unsigned>(std::atoi(argv[++i]));
    else if (a == "--files" && i + 1 < argc) args.files = split_list(argv[++i]);
    else if (a == list_option && i + 1 < argc) args.chosen = split_list(argv[++i]);
    else if (a == "--csv") args.csv = true;
    else {
      std::cerr << "unknown argument " << a << '\n' << usage;
      return 2;
    }
  }
  return std::nullopt;
}

} // namespace gapless::examples
