// SPDX-License-Identifier: MIT
// gapless edit IN.c3d OUT.c3d [--merge A+B[=C],...] [--drop A,B] [--keep A,B] [--rename OLD=NEW,...]
// — markers merged (one marker's trajectory split over two labels), dropped, kept or renamed;
// everything else as read.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "checks.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "methods.hpp"

namespace gapless::cli {

namespace {

/// "A=B" split at its one '='; a usage_error naming `option` otherwise.
std::pair<std::string, std::string> pair_of(const std::string& item, char sep, const std::string& option, const std::string& form) {
  const auto at = item.find(sep);
  if (at == std::string::npos || at == 0 || at + 1 == item.size() || item.find(sep, at + 1) != std::string::npos)
    throw usage_error(option + ": \"" + item + "\" is not " + form);
  return {item.substr(0, at), item.substr(at + 1)};
}

/// Merges marker `b` into `a` (fills `a`'s gaps with `b`'s samples, residuals and camera masks,
/// keeps `a` where both have data) and says what it did; `b` is dropped by the caller.
void merge_into(c3d::recording& rec, index_type a, index_type b, std::ostream& log) {
  auto& c = rec.points;
  const bool words = rec.residuals.cols() == c.markers(), masks = rec.camera_masks.cols() == c.markers();
  index_type taken = 0, both = 0;
  double apart = 0;
  for (index_type r = 0; r < c.frames(); ++r) {
    if (c.is_gap(r, b)) continue;
    if (c.is_gap(r, a)) {
      c.set_position(r, a, c.position(r, b));
      if (words) rec.residuals(r, a) = rec.residuals(r, b);
      if (masks) rec.camera_masks(r, a) = rec.camera_masks(r, b);
      ++taken;
    } else {
      ++both;
      apart = std::max(apart, (c.position(r, a) - c.position(r, b)).norm());
    }
  }
  log << "merged " << c.marker_name(b) << " into " << c.marker_name(a) << ": " << taken << " frames filled from it";
  if (both > 0) log << "; " << both << " frames where both had data (up to " << number_text(apart) << " mm apart): " << c.marker_name(a) << "'s kept";
  log << '\n';
}

} // namespace

void run_edit(const edit_args& o) {
  check_files({o.in}, {o.out});
  if (o.merge.empty() && o.drop.empty() && o.keep.empty() && o.rename.empty())
    throw usage_error("say what to edit: --merge, --drop, --keep or --rename");
  auto rec = load(o.in);
  auto& c = rec.points;
  std::set<index_type> dropped;
  // Merges first: A+B keeps A's name (or C's, A+B=C) and drops B.
  std::vector<std::pair<index_type, std::string>> renames;
  for (const auto& item : split_names(o.merge)) {
    const auto [sources, target] = item.find('=') == std::string::npos ? std::pair{item, std::string()}
                                                                         : pair_of(item, '=', "--merge", "A+B or A+B=NEW");
    const auto [first, second] = pair_of(sources, '+', "--merge", "A+B or A+B=NEW");
    const index_type a = resolve_marker(c, first, "--merge", o.in), b = resolve_marker(c, second, "--merge", o.in);
    if (a == b) throw usage_error("--merge " + item + ": " + c.marker_name(a) + " is named twice");
    if (dropped.contains(a) || dropped.contains(b))
      throw usage_error("--merge " + item + ": " + c.marker_name(dropped.contains(a) ? a : b) + " is already merged into another marker");
    if (c.is_position(a) != c.is_position(b))
      throw usage_error("--merge " + item + ": " + c.marker_name(a) + " and " + c.marker_name(b) +
                        " are not both markers (one is a model output)");
    merge_into(rec, a, b, std::cout);
    dropped.insert(b);
    if (!target.empty()) renames.emplace_back(a, target);
  }
  for (const auto& name : resolve_markers(c, split_names(o.drop), "--drop", o.in)) dropped.insert(c.marker_index(name));
  if (!o.keep.empty()) {
    const auto kept = resolve_markers(c, split_names(o.keep), "--keep", o.in);
    for (index_type m = 0; m < c.markers(); ++m)
      if (std::find(kept.begin(), kept.end(), c.marker_name(m)) == kept.end()) dropped.insert(m);
  }
  for (const auto& item : split_names(o.rename)) {
    const auto [from, to] = pair_of(item, '=', "--rename", "OLD=NEW");
    renames.emplace_back(resolve_marker(c, from, "--rename", o.in), to);
  }
  // Renames: no two points may end with one name.
  std::vector<std::string> names = c.marker_names();
  for (const auto& [m, to] : renames) {
    if (dropped.contains(m)) throw usage_error("--rename: " + c.marker_name(m) + " is dropped; rename a marker that stays");
    names[std::size_t(m)] = to;
  }
  std::set<std::string> taken;
  std::vector<Eigen::Index> keep;
  for (index_type m = 0; m < c.markers(); ++m) {
    if (dropped.contains(m)) continue;
    if (!taken.insert(names[std::size_t(m)]).second)
      throw usage_error("two points would be named " + names[std::size_t(m)] + "; rename one of them to another name");
    keep.push_back(m);
  }
  if (keep.empty()) throw usage_error("every point would be dropped; nothing to write");
  for (const auto& [m, to] : renames) {
    std::cout << "renamed " << c.marker_name(m) << " to " << to << '\n';
    c.rename_marker(m, to);
    if (std::size_t(m) < rec.labels.size()) rec.labels[std::size_t(m)] = to;
  }
  std::vector<std::string> gone;
  for (const index_type m : dropped) gone.push_back(c.marker_name(m));
  if (!gone.empty()) std::cout << "dropped " << gone.size() << (gone.size() == 1 ? " point: " : " points: ") << joined(gone) << '\n';
  const auto out = c3d::select_points(rec, keep);
  save(out, o.in, o.out);
  std::cout << "wrote " << o.out << ": " << out.points.markers() << " of " << c.markers() << " points\n";
}

} // namespace gapless::cli
