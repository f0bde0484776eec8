// SPDX-License-Identifier: MIT
#pragma once
// The repair pipeline of `gapless clean`, shared with `gapless demo`.

#include <iosfwd>
#include <optional>

#include <nlohmann/json_fwd.hpp>

#include "cli.hpp"

namespace gapless::cli {

class take_report;

/// Every option of `gapless clean`, with its default.
nlohmann::json default_clean_config();

/// `user` laid over the defaults; a key the defaults lack is a usage_error naming it.
nlohmann::json clean_config(const nlohmann::json& user);

/// Checks a full configuration (from clean_config) before any work: every stage, every
/// value's type and range, the names of methods and paddings, the donors of the fill method,
/// and, given the rate of the recording, that the low-pass cutoff is usable on it. Throws
/// usage_error naming the option ("config: \"lowpass.cutoff_hz\" must be ...").
void check_clean_config(const nlohmann::json& config, std::optional<double> rate_hz = std::nullopt);

/// relabel → fill → despike → low-pass → virtual markers → floor and heading, as `config`
/// (a full configuration, from clean_config) says; one report line per stage to `log`, and
/// each stage's library report to `details` when given (--json, --report).
c3d::recording clean_recording(c3d::recording rec, const nlohmann::json& config, std::ostream& log,
                               take_report* details = nullptr);

} // namespace gapless::cli
