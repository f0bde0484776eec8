// SPDX-License-Identifier: MIT
#pragma once
// `gapless view` as a function, for `gapless demo`.

#include <iosfwd>
#include <string>

namespace gapless::cli {

/// What `gapless view` is asked: its options, by the same names.
struct view_request {
  std::string in, in2, out, labels, annotations, links, title, vertical = "auto";
  std::string skeleton; ///< a built-in template, a template file, or a file gapless skeleton wrote (never overwritten by `out`); empty: no bones
  double trail = 1.0;
};

/// Writes the player page `r` asks for into `r.out`, with what it wrote to `log`. Throws
/// usage_error on bad input, as the command does.
void write_view(const view_request& r, std::ostream& log);

} // namespace gapless::cli
