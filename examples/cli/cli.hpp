// SPDX-License-Identifier: MIT
#pragma once
// Shared pieces of the `gapless` command-line tool: one thin file per subcommand registers
// itself through the add_* functions below; main.cpp only wires them up.

#include <CLI/CLI.hpp>

#include <filesystem>
#include <iosfwd>
#include <stdexcept>
#include <string>

#include "c3d/c3d.hpp"
#include <gapless/core.hpp>

namespace gapless::cli {

/// A user error (bad usage or bad input): printed as "gapless: error: ..." with exit status 1.
struct usage_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void add_info(CLI::App& app);
void add_convert(CLI::App& app);
void add_fill(CLI::App& app);
void add_filter(CLI::App& app);
void add_clean(CLI::App& app);
void add_segment(CLI::App& app);
void add_splice(CLI::App& app);
void add_compare(CLI::App& app);
void add_synth(CLI::App& app);
void add_demo(CLI::App& app);
void add_plot(CLI::App& app);
void add_view(CLI::App& app);

/// Reads a C3D file; errors name the file.
c3d::recording load(const std::filesystem::path& path);
/// Throws usage_error when `out` is the file `in` (checked before any work is done, and again
/// by `save`).
void refuse_to_overwrite(const std::filesystem::path& in, const std::filesystem::path& out);
/// A recording of `points` alone: residuals 0 (−1 at gaps), no camera masks, no analog data.
c3d::recording recording_of(clip<double> points);
/// Writes `rec` to `out`, refusing to overwrite `in` (the input is never overwritten).
void save(const c3d::recording& rec, const std::filesystem::path& in, const std::filesystem::path& out);

/// The gap report as a fixed-width table (like Vicon Nexus's quality tab).
void print_gap_table(std::ostream& os, const gap_report& report, bool only_markers_with_gaps = false);

} // namespace gapless::cli
