// SPDX-License-Identifier: MIT
// gapless trim IN.c3d OUT.c3d (--range FIRST:LAST | --sign [--context FRAMES] [boundary options])
// — the take cut to a range of its frames, or to the sign segment finds in it; analog samples
// and events go with their frames.
#include <algorithm>
#include <iostream>
#include <tuple>

#include "checks.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "segment.hpp"

namespace gapless::cli {

void run_trim(const trim_args& o) {
  check_files({o.in}, {o.out});
  if (!o.sign && o.bounds.range.empty() && !parse_take_path(o.in).ranged())
    throw usage_error("say what to keep: --range FIRST:LAST, --sign, or IN@FIRST:LAST");
  if (o.sign && !o.bounds.range.empty()) throw usage_error("give --range or --sign, not both");
  // The whole file, so that the report counts its frames and events; IN@FIRST:LAST is a range.
  const auto whole = load_whole(o.in);
  const take_path in = parse_take_path(o.in);
  const auto [from, to] = rows_of(in, whole.points);
  const auto rec = in.ranged() ? c3d::cut(whole, from, to) : whole;
  const auto& take = rec.points;
  index_type begin = 0, end = take.frames();
  std::string why = "the range given";
  if (!o.bounds.range.empty()) {
    std::tie(begin, end) = rows_of_range(o.bounds.range, take);
  } else if (o.sign) {
    const auto bo = o.bounds.options(take);
    if (const auto choice = guess_hands(take, bo.hands, bo.vertical_axis); !choice.refused.empty())
      throw usage_error(o.in + ": " + choice.refused + "; name the hand markers with --hands");
    const auto b = find_sign_boundaries(take, o.bounds);
    begin = std::max<index_type>(0, b.begin - o.context);
    end = std::min<index_type>(take.frames(), b.end + o.context);
    why = "the sign (frames " + std::to_string(take.frame_number(b.begin)) + " to " + std::to_string(take.frame_number(b.end - 1)) +
          ", rule " + b.rule + ")" + (o.context > 0 ? " with " + std::to_string(o.context) + " frames of context each side" : "");
  }
  c3d::cut_report report;
  const auto out = c3d::cut(whole, begin + from, end + from, &report);
  save(out, o.in, o.out);
  std::cout << "kept frames " << report.first_frame << " to " << report.last_frame << " (" << end - begin << " of "
            << report.frames_before << "): " << why << '\n';
  if (whole.analog.cols() > 0)
    std::cout << "analog: " << whole.analog.cols() << " channels, " << out.analog.rows() << " samples kept with their frames\n";
  const std::size_t kept = report.events_kept + report.header_events_kept,
                    dropped = report.events_dropped + report.header_events_dropped;
  if (kept + dropped > 0) std::cout << "events: " << kept << " kept, " << dropped << " outside the frames left out\n";
  std::cout << "wrote " << o.out << " (frame numbers as in the input)\n";
}

} // namespace gapless::cli
