// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// `gapless::clip`: the trajectory container every stage of gapless takes and returns.

#include <Eigen/Core>

#include <cmath>
#include <concepts>
#include <cstddef>
#include <initializer_list>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "gapless/core/error.hpp"
#include "gapless/core/point_role.hpp"

namespace gapless {

using index_type = Eigen::Index;

/// The three coordinates of a marker.
enum class axis : int { x = 0, y = 1, z = 2 };

/// Frame rate and numbering of a clip. `first_frame` is the number of row 0 as the recording
/// counts frames (C3D's first frame, usually 1); row indices inside gapless start at 0.
struct time_base {
  double rate_hz = 100.0;
  long first_frame = 1;

  friend bool operator==(const time_base&, const time_base&) = default;
};

/// Marker trajectories: frames × markers × xyz, in millimetres.
///
/// Storage is one column-major Eigen matrix of `frames()` rows and `3 * markers()` columns;
/// column `3*m + a` is the channel of marker `m`, axis `a`, contiguous in memory. This is the
/// layout the hot paths (filtering and filling a channel) want; see docs/design/layout.md for
/// the measurements behind the choice.
///
/// A marker-frame is a *gap* when any of its coordinates is NaN (writers store all three as
/// NaN). Gaps are the only meaning of NaN. Marker names are unique.
///
/// Every point has a `point_role` (marker unless set otherwise): files store model outputs
/// (joint angles, forces, moments, powers) as points too. Their samples sit in the same matrix
/// in their own unit; `is_position(m)` tells a marker in mm from them, and the stages of
/// gapless work on positions only unless told otherwise.
///
/// Regular value type: copies are deep, `const` use is thread-safe.
template <std::floating_point Real>
class clip {
public:
  using scalar = Real;
  using matrix = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>;
  using point = Eigen::Matrix<Real, 3, 1>;

  clip() = default;

  /// A clip of `frames` frames, every sample a gap.
  clip(std::vector<std::string> marker_names, index_type frames, time_base time = {})
      : names_(std::move(marker_names)), time_(time) {
    detail::expects(frames >= 0, [&] { return "clip: frame count " + std::to_string(frames) + " is negative"; });
    check_time_base(time_);
    index_names();
    roles_.assign(names_.size(), point_role::marker);
    data_.setConstant(frames, 3 * static_cast<index_type>(names_.size()), std::numeric_limits<Real>::quiet_NaN());
  }

  /// A clip over existing samples: `data` is frames × (3·markers), column 3m+a = marker m, axis a.
  clip(std::vector<std::string> marker_names, matrix data, time_base time = {})
      : names_(std::move(marker_names)), data_(std::move(data)), time_(time) {
    check_time_base(time_);
    index_names();
    roles_.assign(names_.size(), point_role::marker);
    detail::expects(data_.cols() == 3 * static_cast<index_type>(names_.size()), [&] {
      return "clip: data has " + std::to_string(data_.cols()) + " columns but " + std::to_string(names_.size()) +
             " markers need " + std::to_string(3 * names_.size());
    });
  }

  // --- shape and metadata -------------------------------------------------------------------
  index_type frames() const noexcept { return data_.rows(); }
  index_type markers() const noexcept { return static_cast<index_type>(names_.size()); }
  const time_base& time() const noexcept { return time_; }
  double rate() const noexcept { return time_.rate_hz; }
  long first_frame() const noexcept { return time_.first_frame; }
  /// The recording's frame number of row `row` (for messages and reports).
  long frame_number(index_type row) const noexcept { return time_.first_frame + static_cast<long>(row); }
  /// Seconds of row `row` from the start of the clip.
  double seconds(index_type row) const noexcept { return static_cast<double>(row) / time_.rate_hz; }

  const std::vector<std::string>& marker_names() const noexcept { return names_; }
  const std::string& marker_name(index_type m) const {
    check_marker(m);
    return names_[static_cast<std::size_t>(m)];
  }
  /// The index of marker `name`, or nothing.
  std::optional<index_type> find_marker(std::string_view name) const {
    auto it = lookup_.find(std::string(name));
    if (it == lookup_.end()) return std::nullopt;
    return it->second;
  }
  /// The index of marker `name`; throws, listing the markers there are, when it is absent.
  index_type marker_index(std::string_view name) const {
    if (auto m = find_marker(name)) return *m;
    std::string known;
    for (std::size_t i = 0; i < names_.size() && i < 12; ++i) known += (i ? ", " : "") + names_[i];
    if (names_.size() > 12) known += ", ... (" + std::to_string(names_.size()) + " in all)";
    detail::fail("no marker named \"" + std::string(name) + "\" in the clip; markers: " + known);
  }
  /// Renames marker `m`; the new name must not belong to another marker.
  void rename_marker(index_type m, std::string name) {
    check_marker(m);
    if (auto other = find_marker(name); other && *other != m)
      detail::fail("cannot rename marker \"" + names_[static_cast<std::size_t>(m)] + "\" to \"" + name +
                   "\": marker " + std::to_string(*other) + " already has that name");
    lookup_.erase(names_[static_cast<std::size_t>(m)]);
    names_[static_cast<std::size_t>(m)] = std::move(name);
    lookup_.emplace(names_[static_cast<std::size_t>(m)], m);
  }

  // --- point roles ---------------------------------------------------------------------------
  /// The role of point `m` (marker unless set).
  point_role role(index_type m) const {
    check_marker(m);
    return roles_[static_cast<std::size_t>(m)];
  }
  const std::vector<point_role>& roles() const noexcept { return roles_; }
  void set_role(index_type m, point_role r) {
    check_marker(m);
    roles_[static_cast<std::size_t>(m)] = r;
  }
  /// Sets every role at once; `roles` has one entry per point.
  void set_roles(std::vector<point_role> roles) {
    detail::expects(roles.size() == names_.size(), [&] {
      return "clip: " + std::to_string(roles.size()) + " roles given for " + std::to_string(names_.size()) + " points";
    });
    roles_ = std::move(roles);
  }
  /// True when point `m` is a position in mm (a marker or a virtual marker).
  bool is_position(index_type m) const { return gapless::is_position(role(m)); }
  /// True when every point is a position (no model outputs).
  bool all_positions() const noexcept {
    for (point_role r : roles_)
      if (!gapless::is_position(r)) return false;
    return true;
  }
  /// The indices of the positions (markers and virtual markers), in order.
  std::vector<index_type> position_indices() const {
    std::vector<index_type> out;
    for (std::size_t m = 0; m < roles_.size(); ++m)
      if (gapless::is_position(roles_[m])) out.push_back(static_cast<index_type>(m));
    return out;
  }

  // --- views (no copies) --------------------------------------------------------------------
  matrix& data() noexcept { return data_; }
  const matrix& data() const noexcept { return data_; }

  /// frames × 3 block of marker `m`.
  auto marker(index_type m) { check_marker(m); return data_.middleCols(3 * m, 3); }
  auto marker(index_type m) const { check_marker(m); return data_.middleCols(3 * m, 3); }
  auto marker(std::string_view name) { return marker(marker_index(name)); }
  auto marker(std::string_view name) const { return marker(marker_index(name)); }

  /// One channel (marker `m`, axis `a`): a contiguous column of `frames()` samples.
  auto channel(index_type m, axis a) { check_marker(m); return data_.col(3 * m + static_cast<int>(a)); }
  auto channel(index_type m, axis a) const { check_marker(m); return data_.col(3 * m + static_cast<int>(a)); }
  /// The channel as a span, for code that is not Eigen.
  std::span<Real> channel_span(index_type m, axis a) {
    check_marker(m);
    return {data_.data() + (3 * m + static_cast<int>(a)) * frames(), static_cast<std::size_t>(frames())};
  }
  std::span<const Real> channel_span(index_type m, axis a) const {
    check_marker(m);
    return {data_.data() + (3 * m + static_cast<int>(a)) * frames(), static_cast<std::size_t>(frames())};
  }

  /// Rows [begin, end) of every channel.
  auto frame_range(index_type begin, index_type end) { check_range(begin, end); return data_.middleRows(begin, end - begin); }
  auto frame_range(index_type begin, index_type end) const { check_range(begin, end); return data_.middleRows(begin, end - begin); }

  point position(index_type row, index_type m) const {
    check_marker(m);
    check_row(row);
    return point(data_(row, 3 * m), data_(row, 3 * m + 1), data_(row, 3 * m + 2));
  }
  void set_position(index_type row, index_type m, const point& p) {
    check_marker(m);
    check_row(row);
    data_(row, 3 * m) = p.x();
    data_(row, 3 * m + 1) = p.y();
    data_(row, 3 * m + 2) = p.z();
  }
  /// True when marker `m` has no valid position at row `row` (any coordinate NaN).
  bool is_gap(index_type row, index_type m) const {
    check_marker(m);
    check_row(row);
    return std::isnan(data_(row, 3 * m)) || std::isnan(data_(row, 3 * m + 1)) || std::isnan(data_(row, 3 * m + 2));
  }
  void set_gap(index_type row, index_type m) { set_position(row, m, point::Constant(std::numeric_limits<Real>::quiet_NaN())); }

  // --- new clips from this one --------------------------------------------------------------
  /// Rows [begin, end) as a clip of their own; its first frame number follows.
  clip sub_clip(index_type begin, index_type end) const {
    check_range(begin, end);
    clip out(names_, matrix(data_.middleRows(begin, end - begin)),
             time_base{time_.rate_hz, time_.first_frame + static_cast<long>(begin)});
    out.roles_ = roles_;
    return out;
  }
  /// The named markers, in the order given, with their roles.
  clip select_markers(std::span<const std::string> wanted) const {
    matrix out(frames(), 3 * static_cast<index_type>(wanted.size()));
    std::vector<point_role> roles(wanted.size());
    for (std::size_t i = 0; i < wanted.size(); ++i) {
      const index_type m = marker_index(wanted[i]);
      out.middleCols(3 * static_cast<index_type>(i), 3) = data_.middleCols(3 * m, 3);
      roles[i] = roles_[static_cast<std::size_t>(m)];
    }
    clip c(std::vector<std::string>(wanted.begin(), wanted.end()), std::move(out), time_);
    c.roles_ = std::move(roles);
    return c;
  }
  /// The points with indices `wanted`, in the order given, with their roles.
  clip select_points(std::span<const index_type> wanted) const {
    std::vector<std::string> names;
    names.reserve(wanted.size());
    for (index_type m : wanted) names.push_back(marker_name(m));
    return select_markers(std::span<const std::string>(names));
  }
  clip select_markers(std::initializer_list<std::string> wanted) const {
    return select_markers(std::span<const std::string>(wanted.begin(), wanted.size()));
  }
  /// Appends `other`'s frames; both clips must have the same markers (matched by name, in any
  /// order) and the same rate.
  void append_frames(const clip& other) {
    detail::expects(other.rate() == rate(), [&] {
      return "append_frames: rate " + std::to_string(other.rate()) + " Hz differs from the clip's " +
             std::to_string(rate()) + " Hz";
    });
    detail::expects(other.markers() == markers(), [&] {
      return "append_frames: the other clip has " + std::to_string(other.markers()) + " markers, this one " +
             std::to_string(markers());
    });
    const index_type old_rows = frames();
    matrix grown(old_rows + other.frames(), data_.cols());
    grown.topRows(old_rows) = data_;
    for (index_type m = 0; m < markers(); ++m)
      grown.block(old_rows, 3 * m, other.frames(), 3) =
          other.data_.middleCols(3 * other.marker_index(names_[static_cast<std::size_t>(m)]), 3);
    data_ = std::move(grown);
  }

  friend bool operator==(const clip& a, const clip& b) {
    if (a.names_ != b.names_ || a.roles_ != b.roles_ || !(a.time_ == b.time_) || a.data_.rows() != b.data_.rows() ||
        a.data_.cols() != b.data_.cols())
      return false;
    // NaN gaps compare equal to NaN gaps: equality is "same samples, same gaps".
    for (index_type i = 0; i < a.data_.size(); ++i) {
      const Real x = a.data_.data()[i], y = b.data_.data()[i];
      if (!(x == y || (std::isnan(x) && std::isnan(y)))) return false;
    }
    return true;
  }

private:
  static void check_time_base(const time_base& t) {
    detail::expects(std::isfinite(t.rate_hz) && t.rate_hz > 0,
                    [&] { return "clip: rate " + std::to_string(t.rate_hz) + " Hz is not a positive number"; });
  }
  void index_names() {
    lookup_.clear();
    lookup_.reserve(names_.size());
    for (std::size_t i = 0; i < names_.size(); ++i) {
      auto [it, inserted] = lookup_.emplace(names_[i], static_cast<index_type>(i));
      if (!inserted)
        detail::fail("clip: marker name \"" + names_[i] + "\" is used twice (markers " +
                     std::to_string(it->second) + " and " + std::to_string(i) + "); names must be unique");
    }
  }
  void check_marker(index_type m) const {
    detail::expects(m >= 0 && m < markers(), [&] {
      return "marker index " + std::to_string(m) + " is out of range; the clip has " + std::to_string(markers()) +
             " markers";
    });
  }
  void check_row(index_type row) const {
    detail::expects(row >= 0 && row < frames(), [&] {
      return "row " + std::to_string(row) + " is out of range; the clip has " + std::to_string(frames()) + " frames";
    });
  }
  void check_range(index_type begin, index_type end) const {
    detail::expects(0 <= begin && begin <= end && end <= frames(), [&] {
      return "frame range [" + std::to_string(begin) + ", " + std::to_string(end) + ") is not inside [0, " +
             std::to_string(frames()) + ")";
    });
  }

  std::vector<std::string> names_;
  std::vector<point_role> roles_;
  std::unordered_map<std::string, index_type> lookup_;
  matrix data_;
  time_base time_;
};

} // namespace gapless
