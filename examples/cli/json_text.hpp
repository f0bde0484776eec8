// SPDX-License-Identifier: MIT
#pragma once
// JSON as text for every command: json_text.cpp is the one file of the tool that compiles
// nlohmann/json's writer (see docs/design/build_time.md).

#include <string>

#include <nlohmann/json_fwd.hpp>

namespace gapless::cli {

/// `j` as nlohmann::json::dump(indent) writes it (−1: on one line); invalid UTF-8 in a string
/// is an error, or, with `replace_invalid`, written as U+FFFD.
std::string json_text(const nlohmann::json& j, int indent = -1, bool replace_invalid = false);

/// The version of the reports' schema (docs/reference/reports.md): raised when a field changes
/// meaning or goes away; new fields do not raise it.
inline constexpr int report_schema_version = 1;

/// `body` (an object) as the report of `command`: {"schema": "gapless-report", "schema_version",
/// "command", "gapless_version", then the body's fields}, printed on stdout when `to_stdout`
/// (--json) and written to `file` unless it is empty (--report FILE.json; a usage_error when it
/// cannot be written).
void emit_report(nlohmann::json body, const std::string& command, bool to_stdout, const std::string& file);

} // namespace gapless::cli
