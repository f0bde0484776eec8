// SPDX-License-Identifier: MIT
#pragma once
// The sign-boundary options shared by `gapless segment` and `gapless splice` (their struct,
// boundary_settings, is in commands.hpp), the --range FIRST:LAST that `gapless segment` and
// `gapless plot` take, and the JSON of boundaries and sentences.

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include <gapless/markers/hands.hpp>
#include <gapless/splice.hpp>

#include "cli.hpp"
#include "commands.hpp"

namespace gapless::cli {

/// Rows [begin, end) of `take` for `--range FIRST:LAST` (the file's frame numbers, both
/// included); a usage_error when the text is not FIRST:LAST or the frames are outside the take.
std::pair<index_type, index_type> rows_of_range(const std::string& range, const clip<double>& take);

/// The axis "x", "y" or "z" names (as --vertical takes it; the option's check lets no other
/// text through).
axis axis_named(const std::string& name);

/// markers::guess_hands and splice::find_sign_boundaries on clips of double, compiled once
/// here for the tool (segment.cpp): every command that guesses hands or finds signs calls these.
markers::hand_choice guess_hands(const clip<double>& take, const std::vector<std::string>& names = {},
                                 axis vertical_axis = axis::z);
/// The rule is --rule's ("speed": splice::speed_minima, "space": splice::signing_space) with
/// --space-fraction; the defaults are the library's.
splice::sign_boundaries find_sign_boundaries(const clip<double>& take, const boundary_settings& s = {});

/// Every sign of `take`, compiled once here: without `sign_takes`, splice::find_all_signs with
/// the boundary options of `s` (its --rule must be speed); with them (--signs: FILE or
/// FILE@FIRST:LAST, an isolated take of each gloss in the sentence's order, named by the
/// file's stem), splice::match_signs, each template's sign cut by `s`'s rule unless its range
/// gives it. No --range either way. Signs below `min_confidence` are left out (and noted).
splice::all_signs find_all_signs(const clip<double>& take, const boundary_settings& s, double min_confidence = 0,
                                 const std::vector<std::string>& sign_takes = {});

/// Every sign as JSON, in the take's frame numbers and rows.
nlohmann::json all_signs_json(const clip<double>& take, const splice::all_signs& a);

/// "given", "by name" or "by movement".
std::string hands_rule_name(markers::hands_rule r);

/// The boundaries as JSON, in the take's frame numbers and rows.
nlohmann::json boundaries_json(const clip<double>& take, const splice::sign_boundaries& b);

/// A spliced sentence as JSON: its rate, parts (sign / transition, in its frame numbers), every
/// frame's source (take file and frame, null in transitions) and the notes. `takes` names the
/// files the `signs` came from.
nlohmann::json sentence_json(const splice::sentence<double>& s, const std::vector<std::string>& takes,
                             const std::vector<splice::sign<double>>& signs);

/// One part of a spliced sentence, as `sentence_json` writes it (frame numbers of the
/// sentence; a transition of no frames has last_frame = first_frame − 1).
struct sentence_part {
  std::string kind; ///< "sign" or "transition"
  long index = 0;   ///< the sign's number from 0, or the transition's (after sign `index`)
  long first_frame = 0, last_frame = 0;
};

/// The parts of a `gapless splice --annotations` file written for `take` (named `take_file`
/// in errors), transitions of no frames left out. A usage_error when the file is missing,
/// not JSON, has no "parts", is at another rate, or a part is malformed or outside the take.
std::vector<sentence_part> read_sentence_parts(const std::string& path, const clip<double>& take,
                                               const std::string& take_file);

} // namespace gapless::cli
