// SPDX-License-Identifier: MIT
// JSON as text (see json_text.hpp).
#include "json_text.hpp"

#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "cli.hpp"

namespace gapless::cli {

std::string json_text(const nlohmann::json& j, int indent, bool replace_invalid) {
  return j.dump(indent, ' ', false,
                replace_invalid ? nlohmann::json::error_handler_t::replace : nlohmann::json::error_handler_t::strict);
}

void emit_report(nlohmann::json body, const std::string& command, bool to_stdout, const std::string& file) {
  nlohmann::json out = {{"schema", "gapless-report"},
                        {"schema_version", report_schema_version},
                        {"command", command},
                        {"gapless_version", "0.1.0"}};
  for (auto& [key, value] : body.items()) out[key] = std::move(value);
  const std::string text = json_text(out, 2) + "\n";
  if (to_stdout) std::cout << text;
  if (file.empty()) return;
  std::ofstream f(file);
  f << text;
  if (!f) throw usage_error("cannot write the report \"" + file + "\"");
}

} // namespace gapless::cli
