// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Calibration of a skeleton template to a take: the body frame and every marker's place in
/// the reference pose, each joint's centre (and a hinge's axis) from the motion where the
/// motion decides it — SCoRE for ball joints and SARA for hinges when both segments carry
/// three markers (Ehrig et al. 2006, 2007), a sphere or circle fit of the child's markers in
/// the parent's frame when the child carries fewer — else from the template's rule; then a
/// refinement of all bone and marker offsets at once, alternating inverse kinematics over a
/// sample of frames with the linear least-squares fit of the offsets to those poses (the
/// skeleton-fitting scheme of O'Brien et al. 2000 and Kirk et al. 2005: each step lowers the
/// same marker residual). Every number comes with what it rests on.

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/error.hpp"
#include "gapless/geometry/rigid.hpp"
#include "gapless/markers/names.hpp"
#include "gapless/skeleton/functional.hpp"
#include "gapless/skeleton/ik.hpp"
#include "gapless/skeleton/skeleton.hpp"
#include "gapless/skeleton/template.hpp"

namespace gapless::skeleton {

struct calibration_options {
  index_type reference_row = -1; ///< the reference pose's row; -1: the earliest row seeing the most markers
  index_type max_frames = 300;   ///< rows sampled (evenly) for the functional fits and the refinement
  int refinement_rounds = 40;    ///< at most this many rounds of pose / offset fits
  /// A functional fit is used when the motion decides it to this (mm): its error estimated as
  /// rms / √(frames × condition) (docs/reference/skeleton_functional.md).
  double max_error_mm = 5;
  index_type min_frames = 20;    ///< nor one resting on fewer sampled rows
  /// nor one of a joint that turns less than this (SCoRE, SARA: the largest rotation of the
  /// child relative to the parent; sphere and circle fits: the child's markers' RMS spread
  /// in the parent's frame, in mm): noise about a still joint fits a small sphere well.
  double min_motion_deg = 5, min_motion_mm = 10;
  ik_options ik;
};

/// What one joint's numbers rest on.
struct joint_calibration {
  std::string joint;
  std::string method;          ///< "SCoRE", "SARA", "sphere fit", "circle fit", "markers A+B", "root"
  index_type frames = 0;       ///< sampled rows the functional fit used (0 for a rule)
  double rms_mm = std::numeric_limits<double>::quiet_NaN();    ///< the fit's residual
  double condition = std::numeric_limits<double>::quiet_NaN(); ///< how well the motion decided it
  std::string declined;        ///< why a functional fit was not used, when it was tried
  double refined_mm = 0;       ///< how far the refinement moved the centre in its parent
};

/// What one marker's offset rests on.
struct marker_calibration {
  std::string marker, segment;
  index_type frames = 0;       ///< sampled rows where it was seen
  double rms_mm = std::numeric_limits<double>::quiet_NaN();    ///< its IK residual over them, after refinement
};

template <std::floating_point Real>
struct calibration {
  body<Real> skeleton;
  index_type reference_row = 0;
  std::vector<joint_calibration> joints;
  std::vector<marker_calibration> markers;
  index_type frames_used = 0;  ///< sampled rows
  double first_rms_mm = 0;     ///< IK marker RMS over them with the first estimate
  double rms_mm = 0;           ///< and after refinement
  int rounds = 0;              ///< refinement rounds run
  std::vector<std::string> notes;
};

namespace detail {

template <std::floating_point Real>
using transform = geometry::rigid_transform<Real>;

inline std::string joined(const std::vector<std::string>& names, const char* sep = "+") {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : sep) + n;
  return out;
}

inline joint_kind parse_kind(const std::string& kind, const std::string& segment) {
  for (auto k : {joint_kind::free, joint_kind::ball, joint_kind::saddle, joint_kind::hinge, joint_kind::fixed})
    if (kind == kind_name(k)) return k;
  gapless::detail::fail("skeleton template: segment '" + segment + "' has joint kind '" + kind +
                        "'; expected free, ball, saddle, hinge or fixed");
}

/// The template checked as a tree: parents first, known kinds, each marker once; the
/// segments' parent indices.
inline std::vector<index_type> template_parents(const skeleton_template& t) {
  using gapless::detail::expects;
  expects(!t.segments.empty(), [&] { return "skeleton template '" + t.name + "' has no segments"; });
  std::vector<index_type> parent(t.segments.size(), -1);
  std::set<std::string> markers_seen, names;
  for (std::size_t s = 0; s < t.segments.size(); ++s) {
    const auto& seg = t.segments[s];
    const auto kind = parse_kind(seg.kind, seg.name);
    expects(names.insert(seg.name).second, [&] { return "skeleton template '" + t.name + "': segment '" + seg.name + "' twice"; });
    if (s == 0) {
      expects(seg.parent.empty() && kind == joint_kind::free, [&] {
        return "skeleton template '" + t.name + "': the first segment '" + seg.name + "' must be the root (no parent, kind free)";
      });
    } else {
      for (std::size_t p = 0; p < s; ++p)
        if (t.segments[p].name == seg.parent) parent[s] = static_cast<index_type>(p);
      expects(parent[s] >= 0, [&] {
        return "skeleton template '" + t.name + "': segment '" + seg.name + "' has parent '" + seg.parent +
               "', which is not a segment listed before it";
      });
      expects(kind != joint_kind::free, [&] { return "skeleton template '" + t.name + "': only the root may be free ('" + seg.name + "')"; });
    }
    const auto axes_needed = static_cast<std::size_t>(kind == joint_kind::saddle ? 2 : kind == joint_kind::hinge ? 1 : 0);
    expects(seg.axes.size() >= axes_needed, [&] {
      return "skeleton template '" + t.name + "': " + seg.kind + " joint '" + seg.name + "' has " +
             std::to_string(seg.axes.size()) + " axes; it needs " + std::to_string(axes_needed);
    });
    for (const auto* list : {&seg.markers, &seg.optional_markers})
      for (const auto& m : *list)
        expects(markers_seen.insert(markers::marker_label(m)).second,
                [&] { return "skeleton template '" + t.name + "': marker '" + m + "' is on two segments"; });
  }
  return parent;
}

} // namespace detail

/// One calibration of `t` to `take`, every functional fit the template asks for tried once;
/// `calibrate` (below) is what to call.
template <std::floating_point Real>
calibration<Real> calibrate_once(const skeleton_template& t, const clip<Real>& take, const calibration_options& options = {}) {
  using gapless::detail::expects;
  using detail::transform;
  using points = Eigen::Matrix<Real, 3, Eigen::Dynamic>;
  const Real nan = std::numeric_limits<Real>::quiet_NaN();
  const auto parent = detail::template_parents(t);
  const auto segments = t.segments.size();

  // Markers: every template marker must be in the take; an optional one is used when the take
  // has it and sees it at least once.
  std::vector<std::string> names;
  std::vector<index_type> segment_of;
  std::vector<index_type> column;
  {
    std::vector<std::string> labels;
    for (index_type m = 0; m < take.markers(); ++m) labels.push_back(markers::marker_label(take.marker_name(m)));
    const auto column_of = [&](const std::string& name) -> index_type {
      const auto want = markers::marker_label(name);
      for (std::size_t m = 0; m < labels.size(); ++m)
        if (labels[m] == want && take.is_position(static_cast<index_type>(m))) return static_cast<index_type>(m);
      return -1;
    };
    std::vector<std::string> missing;
    for (std::size_t s = 0; s < segments; ++s) {
      for (const auto& m : t.segments[s].markers) {
        names.push_back(m);
        segment_of.push_back(static_cast<index_type>(s));
        column.push_back(column_of(m));
        if (column.back() < 0) missing.push_back(m);
      }
      for (const auto& m : t.segments[s].optional_markers)
        if (const index_type c = column_of(m); c >= 0 && take.marker(c).array().isFinite().any()) {
          names.push_back(m);
          segment_of.push_back(static_cast<index_type>(s));
          column.push_back(c);
        }
    }
    expects(missing.empty(), [&] {
      return "calibrate: the take has no marker " + detail::joined(missing, ", ") + " of template '" + t.name +
             "'; choose a template for this marker set, or write one (gapless skeleton --write-template FILE.json writes a "
             "built-in one to edit; docs/design/skeleton_templates.md)";
    });
  }
  const auto frames = take.frames();
  expects(frames >= options.min_frames, [&] {
    return "calibrate: the take has " + std::to_string(frames) + " frames; calibration needs at least " +
           std::to_string(options.min_frames) + " frames of the joints moving (a few seconds through their range)";
  });
  auto seen = [&](index_type row, std::size_t i) { return take.position(row, column[i]).allFinite(); };
  auto at = [&](index_type row, std::size_t i) { return vec3<Real>(take.position(row, column[i])); };

  // Degrees of freedom against the markers that decide them.
  {
    std::vector<index_type> carried(segments, 0);
    for (auto s : segment_of) ++carried[static_cast<std::size_t>(s)];
    for (std::size_t s = segments; s-- > 1;) carried[static_cast<std::size_t>(parent[s])] += carried[s];
    for (std::size_t s = 0; s < segments; ++s) {
      const auto kind = detail::parse_kind(t.segments[s].kind, t.segments[s].name);
      const index_type need = kind == joint_kind::free ? 3 : kind == joint_kind::ball ? 2 : kind == joint_kind::fixed ? 0 : 1;
      expects(carried[s] >= need, [&] {
        return "calibrate: segment '" + t.segments[s].name + "' (" + t.segments[s].kind + " joint, " +
               std::to_string(degrees_of_freedom(kind)) + " degrees of freedom) and the segments below it carry " +
               std::to_string(carried[s]) + " markers; it needs at least " + std::to_string(need) +
               ": add markers to the template or give the joint fewer degrees of freedom";
      });
    }
  }
  // Every marker the template needs is seen at least once.
  {
    std::vector<std::string> empty;
    for (std::size_t i = 0; i < names.size(); ++i)
      if (!take.marker(column[i]).array().isFinite().any()) empty.push_back(names[i]);
    expects(empty.empty(), [&] {
      return "calibrate: " + std::string(empty.size() == 1 ? "marker " : "markers ") + detail::joined(empty, ", ") + " of template '" +
             t.name + (empty.size() == 1 ? "' is" : "' are") + " in the take but never seen (a gap in every frame); choose or write a template without " +
             (empty.size() == 1 ? "it" : "them");
    });
  }

  calibration<Real> out;
  // The reference row: the earliest seeing the most markers.
  if (options.reference_row >= 0) {
    expects(options.reference_row < frames, [&] {
      return "calibrate: reference row " + std::to_string(options.reference_row) + " of a take of " + std::to_string(frames) + " frames";
    });
    out.reference_row = options.reference_row;
  } else {
    index_type best = -1;
    for (index_type r = 0; r < frames; ++r) {
      index_type n = 0;
      for (std::size_t i = 0; i < names.size(); ++i) n += seen(r, i) ? 1 : 0;
      if (n > best) {
        best = n;
        out.reference_row = r;
      }
    }
  }
  const index_type ref = out.reference_row;
  auto index_of = [&](const std::string& name) -> std::size_t {
    const auto want = markers::marker_label(name);
    for (std::size_t i = 0; i < names.size(); ++i)
      if (markers::marker_label(names[i]) == want) return i;
    gapless::detail::fail("skeleton template '" + t.name + "': '" + name + "' in a rule is on no segment of the template");
  };
  auto mean_at_ref = [&](const std::vector<std::string>& list, const std::string& what) {
    vec3<Real> sum = vec3<Real>::Zero();
    int n = 0;
    for (const auto& name : list)
      if (const auto i = index_of(name); seen(ref, i)) {
        sum += at(ref, i);
        ++n;
      }
    expects(n > 0, [&] {
      return "calibrate: none of " + detail::joined(list, ", ") + " (" + what + ") is seen in the reference row " +
             std::to_string(ref) + " (frame " + std::to_string(take.frame_number(ref)) + "); pick another reference row";
    });
    return vec3<Real>(sum / Real(n));
  };

  // The body frame.
  mat3<Real> axes;
  {
    const vec3<Real> x = (mean_at_ref(t.frame.right, "the body frame's right") - mean_at_ref(t.frame.left, "the body frame's left")).normalized();
    vec3<Real> z = mean_at_ref(t.frame.upper, "the body frame's top") - mean_at_ref(t.frame.lower, "the body frame's bottom");
    z = (z - x * x.dot(z)).normalized();
    axes.col(0) = x;
    axes.col(1) = z.cross(x);
    axes.col(2) = z;
    expects(axes.allFinite(), [&] { return std::string("calibrate: the body frame's markers coincide in the reference row"); });
  }

  // Rows sampled for the fits.
  std::vector<index_type> rows;
  const index_type stride = std::max<index_type>(1, (frames + options.max_frames - 1) / std::max<index_type>(1, options.max_frames));
  for (index_type r = 0; r < frames; r += stride) rows.push_back(r);
  out.frames_used = static_cast<index_type>(rows.size());

  // Each segment with three markers seen in the reference row: its motion from the reference
  // (reference world → world at the row), per sampled row; NaN where it cannot be fitted.
  std::vector<std::vector<std::size_t>> on_segment(segments);
  for (std::size_t i = 0; i < names.size(); ++i) on_segment[static_cast<std::size_t>(segment_of[i])].push_back(i);
  std::vector<std::vector<transform<Real>>> motion_of(segments);
  transform<Real> none;
  none.rotation.setConstant(nan);
  none.translation.setConstant(nan);
  for (std::size_t s = 0; s < segments; ++s) {
    std::vector<std::size_t> usable;
    for (auto i : on_segment[s])
      if (seen(ref, i)) usable.push_back(i);
    if (usable.size() < 3) continue;
    motion_of[s].assign(rows.size(), none);
    for (std::size_t k = 0; k < rows.size(); ++k) {
      std::vector<std::size_t> both;
      for (auto i : usable)
        if (seen(rows[k], i)) both.push_back(i);
      if (both.size() < 3) continue;
      points from(3, static_cast<Eigen::Index>(both.size())), to(3, static_cast<Eigen::Index>(both.size()));
      for (std::size_t b = 0; b < both.size(); ++b) {
        from.col(static_cast<Eigen::Index>(b)) = at(ref, both[b]);
        to.col(static_cast<Eigen::Index>(b)) = at(rows[k], both[b]);
      }
      motion_of[s][k] = geometry::fit_rigid<Real>(from, to);
    }
  }
  auto has_motion = [&](std::size_t s) { return !motion_of[s].empty(); };

  // Reference positions of the markers: seen there, or carried back from the nearest sampled
  // row by the motion of their segment (or its nearest ancestor that has one).
  std::vector<vec3<Real>> reference(names.size(), vec3<Real>::Constant(nan));
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (seen(ref, i)) {
      reference[i] = at(ref, i);
      continue;
    }
    auto s = static_cast<std::size_t>(segment_of[i]);
    while (!has_motion(s) && parent[s] >= 0) s = static_cast<std::size_t>(parent[s]);
    index_type best = -1;
    for (std::size_t k = 0; k < rows.size(); ++k)
      if (seen(rows[k], i) && has_motion(s) && motion_of[s][k].rotation.allFinite() &&
          (best < 0 || std::abs(rows[k] - ref) < std::abs(rows[static_cast<std::size_t>(best)] - ref)))
        best = static_cast<index_type>(k);
    expects(best >= 0, [&] {
      return "calibrate: marker '" + names[i] + "' is not seen in the reference row " + std::to_string(ref) +
             " nor in any sampled row where its segment can be placed; give a reference row where it is seen";
    });
    reference[i] = motion_of[s][static_cast<std::size_t>(best)].inverse()(at(rows[static_cast<std::size_t>(best)], i));
    out.notes.push_back("marker " + names[i] + " is not seen in the reference row; its place there is carried back from row " +
                        std::to_string(rows[static_cast<std::size_t>(best)]));
  }

  // Joint centres (reference world) and hinge axes.
  std::vector<vec3<Real>> centre(segments, vec3<Real>::Zero());
  std::vector<std::optional<vec3<Real>>> fitted_axis(segments);
  auto decides = [&](Real rms_mm, index_type fit_frames, Real condition) {
    return condition > 0 && double(rms_mm) <= options.max_error_mm * std::sqrt(double(fit_frames) * double(condition));
  };
  for (std::size_t s = 0; s < segments; ++s) {
    const auto& seg = t.segments[s];
    joint_calibration report;
    report.joint = seg.name;
    const auto kind = detail::parse_kind(seg.kind, seg.name);
    bool decided = false;
    // A fit's report, and its centre (and axis) when the motion decides it.
    auto note_fit = [&](const char* method, const auto& fit) {
      report.method = method;
      report.frames = fit.frames;
      report.rms_mm = double(fit.rms_mm);
      report.condition = double(fit.condition);
      return decides(fit.rms_mm, fit.frames, fit.condition);
    };
    auto use_centre = [&](const char* method, const centre_fit<Real>& fit) {
      if (note_fit(method, fit) && fit.in_parent.allFinite()) {
        centre[s] = fit.in_parent;
        decided = true;
      }
    };
    auto use_axis = [&](const char* method, const axis_fit<Real>& fit) {
      if (note_fit(method, fit) && fit.point_in_parent.allFinite()) {
        centre[s] = fit.point_in_parent;
        fitted_axis[s] = fit.direction_in_parent;
        decided = true;
      }
    };
    if (s > 0 && seg.functional) {
      const auto p = static_cast<std::size_t>(parent[s]);
      if (!has_motion(p)) {
        report.declined = "its parent " + t.segments[p].name + " carries fewer than three markers seen in the reference row";
      } else if (has_motion(s)) {
        std::vector<transform<Real>> a, b;
        for (std::size_t k = 0; k < rows.size(); ++k)
          if (motion_of[p][k].rotation.allFinite() && motion_of[s][k].rotation.allFinite()) {
            a.push_back(motion_of[p][k]);
            b.push_back(motion_of[s][k]);
          }
        double turned = 0; // the child's largest rotation relative to the parent, degrees
        for (std::size_t f = 0; f < a.size(); ++f)
          turned = std::max(turned, double(Eigen::AngleAxis<Real>(a[f].rotation.transpose() * b[f].rotation).angle()) * 180 / std::numbers::pi);
        if (static_cast<index_type>(a.size()) < options.min_frames) {
          report.declined = "only " + std::to_string(a.size()) + " sampled rows place both segments";
        } else if (turned < options.min_motion_deg) {
          const long degrees = std::lround(turned);
          report.declined = "the joint turns only " + std::to_string(degrees) + (degrees == 1 ? " degree" : " degrees");
        } else {
          if (kind == joint_kind::hinge) use_axis("SARA", sara<Real>(a, b));
          else use_centre("SCoRE", score<Real>(a, b));
        }
      } else if (!on_segment[s].empty()) {
        std::vector<points> tracks;
        for (auto i : on_segment[s]) {
          std::vector<vec3<Real>> cols;
          for (std::size_t k = 0; k < rows.size(); ++k)
            if (seen(rows[k], i) && motion_of[p][k].rotation.allFinite()) cols.push_back(motion_of[p][k].inverse()(at(rows[k], i)));
          points track(3, static_cast<Eigen::Index>(cols.size()));
          for (std::size_t c = 0; c < cols.size(); ++c) track.col(static_cast<Eigen::Index>(c)) = cols[c];
          if (static_cast<index_type>(cols.size()) >= options.min_frames) tracks.push_back(std::move(track));
        }
        double spread = 0; // the markers' largest RMS distance from their mean, mm
        for (const auto& track : tracks) {
          const vec3<Real> mean = track.rowwise().mean();
          spread = std::max(spread, std::sqrt(double((track.colwise() - mean).squaredNorm()) / double(track.cols())));
        }
        if (tracks.empty()) {
          report.declined = "its markers are seen in fewer than " + std::to_string(options.min_frames) + " sampled rows";
        } else if (spread < options.min_motion_mm) {
          report.declined = "its markers move only " + std::to_string(long(std::lround(spread))) + " mm RMS in the parent's frame";
        } else {
          if (kind == joint_kind::hinge) use_axis("circle fit", circle_axis<Real>(std::span<const points>(tracks)));
          else use_centre("sphere fit", sphere_centre<Real>(std::span<const points>(tracks)));
        }
      }
      // A fit far from the segment's markers is a fit of noise.
      if (decided && !on_segment[s].empty()) {
        Real nearest = std::numeric_limits<Real>::infinity();
        for (auto i : on_segment[s]) nearest = std::min(nearest, (reference[i] - centre[s]).norm());
        if (nearest > Real(600)) {
          decided = false;
          fitted_axis[s].reset();
          report.declined = "the fitted centre is " + std::to_string(long(nearest)) + " mm from the segment's markers";
        }
      }
      if (!decided && report.declined.empty() && !report.method.empty())
      {
        char condition[32];
        std::snprintf(condition, sizeof condition, "%.2g", report.condition);
        const double error = report.condition > 0 ? report.rms_mm / std::sqrt(double(report.frames) * report.condition) : 0;
        report.declined = report.condition > 0 && std::isfinite(error)
                              ? "the motion decides it only to about " + std::to_string(long(std::lround(error))) + " mm (condition " + condition + ")"
                              : std::string("the motion does not decide it (condition ") + condition + ")";
      }
    }
    if (!decided) {
      const std::vector<std::string> rule =
          !seg.centre.empty() ? seg.centre : seg.markers.empty() ? std::vector<std::string>{} : std::vector<std::string>{seg.markers.front()};
      expects(!rule.empty(), [&] {
        return "calibrate: segment '" + seg.name + "' carries no marker and has no centre rule; give it \"centre\" markers in the template";
      });
      vec3<Real> sum = vec3<Real>::Zero();
      for (const auto& name : rule) sum += reference[index_of(name)];
      const vec3<Real> offset(Real(seg.centre_offset_mm[0]), Real(seg.centre_offset_mm[1]), Real(seg.centre_offset_mm[2]));
      centre[s] = sum / Real(rule.size()) + axes * offset;
      if (!report.method.empty()) report.method += " declined; ";
      report.method += (s == 0 ? "root at markers " : "markers ") + detail::joined(rule);
    }
    out.joints.push_back(report);
  }

  // The body with the first estimate.
  body<Real>& b = out.skeleton;
  b.name = t.name;
  for (std::size_t s = 0; s < segments; ++s) {
    const auto& seg = t.segments[s];
    joint<Real> j;
    j.name = seg.name;
    j.parent = parent[s];
    j.kind = detail::parse_kind(seg.kind, seg.name);
    if (s > 0) j.offset = axes.transpose() * (centre[s] - centre[static_cast<std::size_t>(parent[s])]);
    for (std::size_t a = 0; a < std::min<std::size_t>(2, seg.axes.size()); ++a)
      j.axes[a] = vec3<Real>(Real(seg.axes[a][0]), Real(seg.axes[a][1]), Real(seg.axes[a][2])).normalized();
    if (fitted_axis[s]) {
      vec3<Real> d = axes.transpose() * *fitted_axis[s];
      if (!seg.axes.empty() && d.dot(j.axes[0]) < 0) d = -d;
      j.axes[0] = d.normalized();
    }
    constexpr double degree = std::numbers::pi / 180;
    for (std::size_t a = 0; a < std::min<std::size_t>(2, seg.limits_deg.size()); ++a) {
      j.lower[a] = Real(seg.limits_deg[a][0] * degree);
      j.upper[a] = Real(seg.limits_deg[a][1] * degree);
    }
    b.joints.push_back(j);
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    segment_marker<Real> m;
    m.name = names[i];
    m.segment = segment_of[i];
    m.offset = axes.transpose() * (reference[i] - centre[static_cast<std::size_t>(segment_of[i])]);
    b.markers.push_back(m);
  }
  validate(b);
  const auto first = b;

  // Refinement: poses for the current offsets, then the offsets for those poses.
  const auto joints = static_cast<Eigen::Index>(segments);
  const Eigen::Index unknowns = 3 * (joints - 1) + 3 * static_cast<Eigen::Index>(names.size());
  std::vector<index_type> body_columns(column.begin(), column.end());
  Eigen::Matrix<Real, 3, Eigen::Dynamic> targets;
  std::vector<Real> residual(names.size());
  std::vector<std::vector<Real>> residuals(rows.size(), std::vector<Real>(names.size(), nan));
  std::vector<pose<Real>> poses(rows.size());
  auto solve_rows = [&]() {
    ik_solver<Real> solver(b, options.ik);
    double sum = 0;
    index_type n = 0;
    bool have = false;
    pose<Real> current;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      marker_targets(take, std::span<const index_type>(body_columns), rows[k], targets);
      if (!have) current = solver.initial_pose(targets);
      const Real rms = solver.solve(targets, current, residual);
      have = std::isfinite(rms);
      poses[k] = current;
      residuals[k].assign(residual.begin(), residual.end());
      for (auto r : residual)
        if (std::isfinite(r)) {
          sum += double(r) * double(r);
          ++n;
        }
    }
    return n > 0 ? std::sqrt(sum / double(n)) : 0.0;
  };
  double rms = solve_rows();
  out.first_rms_mm = rms;
  std::vector<transform<Real>> frames_at;
  Eigen::Matrix<Real, Eigen::Dynamic, 1> anchor(unknowns);
  for (Eigen::Index j = 1; j < joints; ++j) anchor.template segment<3>(3 * (j - 1)) = b.joints[static_cast<std::size_t>(j)].offset;
  for (std::size_t i = 0; i < names.size(); ++i)
    anchor.template segment<3>(3 * (joints - 1) + 3 * static_cast<Eigen::Index>(i)) = b.markers[i].offset;
  for (int round = 0; round < options.refinement_rounds; ++round) {
    Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic> normal = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>::Zero(unknowns, unknowns);
    Eigen::Matrix<Real, Eigen::Dynamic, 1> rhs = Eigen::Matrix<Real, Eigen::Dynamic, 1>::Zero(unknowns);
    std::vector<std::pair<Eigen::Index, mat3<Real>>> terms;
    const Real scale = Real(options.ik.scale_mm);
    for (std::size_t k = 0; k < rows.size(); ++k) {
      segment_frames(b, poses[k], frames_at);
      for (std::size_t i = 0; i < names.size(); ++i) {
        const Real r = residuals[k][i];
        if (!std::isfinite(r)) continue;
        const Real w = 1 / (1 + (r / scale) * (r / scale));
        terms.clear();
        const auto s = segment_of[i];
        terms.emplace_back(3 * (joints - 1) + 3 * static_cast<Eigen::Index>(i), frames_at[static_cast<std::size_t>(s)].rotation);
        for (index_type j = s; j > 0; j = parent[static_cast<std::size_t>(j)])
          terms.emplace_back(3 * (j - 1), frames_at[static_cast<std::size_t>(parent[static_cast<std::size_t>(j)])].rotation);
        const vec3<Real> target = at(rows[k], i) - poses[k].root_position;
        for (const auto& [ia, ra] : terms) {
          rhs.template segment<3>(ia) += w * ra.transpose() * target;
          for (const auto& [ib, rb] : terms) normal.template block<3, 3>(ia, ib) += w * ra.transpose() * rb;
        }
      }
    }
    // A light pull towards the first estimate settles what the motion leaves free (a hinge's
    // centre along its axis, the root's origin among its markers, a joint that never moves):
    // as much as a twentieth of the sampled rows' observations of one marker.
    const Real pull = Real(0.05) * Real(rows.size());
    normal.diagonal().array() += pull;
    rhs += pull * anchor;
    const Eigen::Matrix<Real, Eigen::Dynamic, 1> solution = normal.ldlt().solve(rhs);
    if (!solution.allFinite()) break;
    const auto before = b;
    for (Eigen::Index j = 1; j < joints; ++j) b.joints[static_cast<std::size_t>(j)].offset = solution.template segment<3>(3 * (j - 1));
    for (std::size_t i = 0; i < names.size(); ++i)
      b.markers[i].offset = solution.template segment<3>(3 * (joints - 1) + 3 * static_cast<Eigen::Index>(i));
    const double next = solve_rows();
    ++out.rounds;
    if (!(next < rms)) { // no better: keep the offsets before this round
      b = before;
      solve_rows();
      break;
    }
    const bool settled = rms - next < 0.002 * rms;
    rms = next;
    if (settled) break;
  }
  out.rms_mm = rms;
  for (std::size_t s = 1; s < segments; ++s) out.joints[s].refined_mm = double((b.joints[s].offset - first.joints[s].offset).norm());
  for (std::size_t i = 0; i < names.size(); ++i) {
    marker_calibration m;
    m.marker = names[i];
    m.segment = t.segments[static_cast<std::size_t>(segment_of[i])].name;
    double sum = 0;
    for (std::size_t k = 0; k < rows.size(); ++k)
      if (std::isfinite(residuals[k][i])) {
        sum += double(residuals[k][i]) * double(residuals[k][i]);
        ++m.frames;
      }
    if (m.frames > 0) m.rms_mm = std::sqrt(sum / double(m.frames));
    out.markers.push_back(m);
  }
  return out;
}

/// Calibrates template `t` to `take` (see the file comment). Throws, naming what is wrong and
/// what to do, when a template marker is not in the take, the take is too short, a rule's
/// markers are never seen, or a segment and its children carry too few markers for its
/// joint's degrees of freedom.
///
/// The reference pose sets the segment frames, and with them the template's hinge and saddle
/// axes: a reference far from the pose the template describes (an arm raised and turned, where
/// the template's elbow axes assume it hanging) leaves markers that no pose fits. So when the
/// reference row is calibrate's choice and the worst marker's RMS is above max(10 mm, 3 × the
/// take's), four more rows that see as many of the template's markers (at 1/5 … 4/5 of them)
/// are tried beside it on at most 50 rows and 5 rounds, the best is calibrated in full, and
/// kept, with a note, when its RMS is lower (docs/reference/skeleton_calibrate.md: the demo's
/// natural cat-black from its first frame, the left arm raised, LELB 26.3 mm and 4.12 mm over
/// all markers; from the row the retry finds, 0.37 mm).
template <std::floating_point Real>
calibration<Real> calibrate(const skeleton_template& t, const clip<Real>& take, const calibration_options& options = {}) {
  auto best = calibrate_once(t, take, options);
  const auto worst =
      std::max_element(best.markers.begin(), best.markers.end(), [](const auto& a, const auto& b) { return !(a.rms_mm >= b.rms_mm); });
  if (options.reference_row >= 0 || worst == best.markers.end() || !(worst->rms_mm > std::max(10.0, 3 * best.rms_mm))) return best;
  // The rows that see as many of the template's markers as the first reference row does.
  std::set<std::string> wanted;
  for (const auto& seg : t.segments)
    for (const auto& m : seg.markers) wanted.insert(markers::marker_label(m));
  std::vector<index_type> columns;
  for (index_type m = 0; m < take.markers(); ++m)
    if (take.is_position(m) && wanted.contains(markers::marker_label(take.marker_name(m)))) columns.push_back(m);
  auto seen_in = [&](index_type r) {
    index_type n = 0;
    for (auto m : columns) n += take.is_gap(r, m) ? 0 : 1;
    return n;
  };
  const index_type most = seen_in(best.reference_row);
  std::vector<index_type> rows;
  for (index_type r = 0; r < take.frames(); ++r)
    if (seen_in(r) >= most) rows.push_back(r);
  const std::string first_marker = worst->marker;
  const double first_worst = worst->rms_mm, first_rms = best.rms_mm;
  const index_type first_row = best.reference_row;
  // Trials on fewer rows and rounds, the first row among them for a fair comparison; the best
  // row is then calibrated in full. A row the calibration refuses is passed over.
  auto trial_options = options;
  trial_options.max_frames = std::min<index_type>(options.max_frames, 50);
  trial_options.refinement_rounds = std::min(options.refinement_rounds, 5);
  auto trial = [&](index_type row) {
    trial_options.reference_row = row;
    try {
      return calibrate_once(t, take, trial_options).rms_mm;
    } catch (const invalid_argument&) {
      return std::numeric_limits<double>::infinity();
    }
  };
  double trial_best = trial(first_row);
  index_type trial_row = first_row;
  for (int k = 1; k <= 4; ++k) {
    const index_type row = rows[rows.size() * std::size_t(k) / 5];
    if (row == first_row) continue;
    if (const double rms = trial(row); rms < trial_best) {
      trial_best = rms;
      trial_row = row;
    }
  }
  if (trial_row != first_row) {
    auto again_options = options;
    again_options.reference_row = trial_row;
    auto again = calibrate_once(t, take, again_options);
    if (again.rms_mm < best.rms_mm) best = std::move(again);
  }
  if (best.reference_row != first_row) {
    char text[400];
    std::snprintf(text, sizeof text,
                  "the first reference row (%ld) left %s at %.1f mm RMS (%.2f mm over all markers): a pose far from the template's, whose "
                  "joint axes are set there; row %ld, which sees as many markers, fits better (%.2f mm over all markers)",
                  long(first_row), first_marker.c_str(), first_worst, first_rms, long(best.reference_row), best.rms_mm);
    best.notes.emplace_back(text);
  }
  return best;
}

} // namespace gapless::skeleton
