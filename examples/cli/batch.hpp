// SPDX-License-Identifier: MIT
#pragma once
// The folder form of `gapless clean`, `fill` and `filter` (docs/howto/batch.md):
// `gapless clean DIR -o OUTDIR [--jobs N] [--report FILE.json] [--overwrite]` runs the
// single-file command on every *.c3d of DIR, on N worker threads, each file's log in
// OUTDIR/NAME.log; a progress line on stderr, a summary table on stdout, exit status 1 when
// any file failed.

#include <functional>
#include <iosfwd>
#include <optional>
#include <string>

#include "cli.hpp"

namespace gapless::cli {

/// What a command's folder form is asked: its input folder and the folder options.
struct batch_request {
  std::string command;          ///< "clean", "fill", "filter": for the messages and the report
  std::string in;               ///< IN as given: a folder (the batch) or a file
  std::string out;              ///< the positional OUT (refused with a folder IN)
  std::string output;           ///< -o/--output OUTDIR
  std::string report;           ///< --report FILE.json ("" for none)
  std::optional<unsigned> jobs; ///< --jobs N (0: the machine's cores; not given: 1)
  bool overwrite = false;       ///< --overwrite: replace outputs and logs already in OUTDIR
  bool json = false;            ///< --json: one take's report on stdout (refused with a folder IN)
};

/// The numbers one file's run gives the summary (gaps as `report_gaps` counts them).
struct take_numbers {
  index_type gaps_before = 0, gaps_after = 0;
  index_type missing_before = 0, missing_after = 0; ///< missing marker-frames
  std::optional<index_type> spikes;                 ///< filter: samples the despiking replaced
};

/// The work of the command on one file: reads `in`, writes `out`, prints to `log` what the
/// single-file command prints; throws on failure (the message is the file's error).
using take_work = std::function<take_numbers(const std::string& in, const std::string& out, std::ostream& log)>;

/// True when the request is the folder form: IN is an existing folder (where --json is
/// refused: a batch's report is --report). With a file IN it refuses the folder options (-o,
/// --jobs, --overwrite) in words, so the single-file command then runs exactly as it always has.
bool is_batch(const batch_request& r);

/// Reads a take of a batch as `load` does (its checks, the reader's note of renamed labels),
/// the note going to `log` rather than to stderr.
c3d::recording load_into_log(const std::string& file, std::ostream& log);

/// Runs `work` on every *.c3d of `r.in` (sorted by name, not recursive) into `r.output`,
/// after checking everything that can be checked before any work (the folders, outputs already
/// there, the report file). Throws usage_error before any work for a bad request, and at the
/// end, after the summary (and the report), when any file failed.
void run_batch(const batch_request& r, const take_work& work);

} // namespace gapless::cli
