// SPDX-License-Identifier: MIT
#pragma once
// Skeletons as JSON for `gapless skeleton` and `gapless bvh` (docs/howto/skeleton.md): a
// template (skeleton::skeleton_template, field for field), a calibrated body and the
// calibration's report, written with their fields in the order of the structs (ordered_json).
// Only declarations here; skeleton_json.cpp builds, prints and reads the JSON.

#include <string>

#include <nlohmann/json_fwd.hpp>

#include <gapless/skeleton/calibrate.hpp>
#include <gapless/skeleton/skeleton.hpp>
#include <gapless/skeleton/template.hpp>

namespace gapless::cli {

/// `t` as JSON: {"name", "segments": [{"name", "parent", "kind", "markers", "centre",
/// "centre_offset_mm", "functional", "axes", "limits_deg", "optional_markers"}], "frame": {"left", "right",
/// "lower", "upper"}} — every field of skeleton_template, in its order.
nlohmann::ordered_json template_to_json(const skeleton::skeleton_template& t);

/// The template `j` describes (the format of `template_to_json`). A segment's fields other
/// than "name" may be left out (they take skeleton::segment_template's defaults); an unknown
/// field, a wrong type, a direction that is not three finite numbers, or a limit that is not
/// a pair is an error (usage_error) naming `source`, the segment and what was expected. The
/// tree itself (parents, kinds, markers on two segments) is checked by calibrate.
skeleton::skeleton_template template_from_json(const nlohmann::json& j, const std::string& source);

/// The template of the file `path` (a JSON file, as `template_from_json` reads it); a file
/// that is not JSON is an error naming its line and column.
skeleton::skeleton_template read_template_file(const std::string& path);

/// The body as JSON: {"name", "units": "mm", "joints": [{"name", "parent" (null for the
/// root), "kind", "offset_mm", "axes", "limits_deg"}], "markers": [{"name", "segment",
/// "offset_mm", "weight"}]}. "axes" holds the axes the kind uses (hinge 1, saddle 2, else
/// none), in the parent's frame; "limits_deg" one [lower, upper] pair per limited angle (null
/// for an end without a limit), empty for no limits.
nlohmann::ordered_json body_to_json(const skeleton::body<double>& b);

/// The body `j` describes (the format of `body_to_json`), checked by skeleton::validate;
/// errors (usage_error) name `source` and the joint or marker.
skeleton::body<double> body_from_json(const nlohmann::json& j, const std::string& source);

/// What `gapless skeleton` writes: {"format", "source", "template", "skeleton" (body_to_json),
/// "calibration": {"reference_row", "reference_frame", "frames_used", "first_rms_mm",
/// "rms_mm", "rounds", "notes", "joints": [...], "markers": [...]}}. `take_first_frame`
/// turns the reference row into the file's frame number.
nlohmann::ordered_json calibration_to_json(const skeleton::calibration<double>& c, const skeleton::skeleton_template& t,
                                   const std::string& source, index_type take_first_frame);

/// `j` as the files of gapless skeleton are written: fields in the order above, one per line,
/// indented by two spaces; an array of numbers or strings on one line when it fits in 100
/// characters. Ends with a newline.
std::string skeleton_json_text(const nlohmann::ordered_json& j);

/// The text of the files `gapless skeleton` writes: skeleton_json_text of template_to_json and
/// of calibration_to_json (a command that writes them needs no JSON header of its own).
std::string template_file_text(const skeleton::skeleton_template& t);
std::string calibration_file_text(const skeleton::calibration<double>& c, const skeleton::skeleton_template& t,
                                  const std::string& source, index_type take_first_frame);

/// The body of a file `gapless skeleton` wrote (its "skeleton"); errors name the file.
skeleton::body<double> read_skeleton_file(const std::string& path);
/// The same from the file's JSON `j`, already parsed (gapless view reads it once to tell a
/// skeleton file from a template file).
skeleton::body<double> skeleton_file_body(const nlohmann::json& j, const std::string& path);

/// "functional" when a fit of the motion decided the joint (SCoRE, SARA, a sphere or circle
/// fit), "rule" when the template's rule did (a declined fit included), "root" for the root.
std::string decided_by(const skeleton::joint_calibration& j);

} // namespace gapless::cli
