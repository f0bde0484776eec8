// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// A skeleton template proposed from a take whose marker set no template knows: the markers
/// that keep their distances to each other are grouped into rigid clusters, the clusters are
/// joined into a tree by a minimum spanning tree of how well a joint explains their relative
/// motion, and each joint gets a centre rule so that `calibrate` always has a fallback. The
/// result is meant to be written out (`gapless skeleton --write-template`), read and edited;
/// the report says what decided every part. Method, defaults and what it cannot decide:
/// docs/reference/skeleton_propose.md.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <concepts>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "gapless/core/clip.hpp"
#include "gapless/core/error.hpp"
#include "gapless/geometry/rigid.hpp"
#include "gapless/markers/names.hpp"
#include "gapless/markers/vertical.hpp"
#include "gapless/skeleton/template.hpp"

namespace gapless::skeleton {

struct propose_options {
  /// A marker is used when seen in at least this many frames, and a pair of markers is judged
  /// on the frames where both are seen only when there are this many (calibrate's own minimum).
  index_type min_frames = 20;
  /// A pair is rigid when the spread of its distance is at most the larger of these: 5 mm
  /// (skin and marker wobble on a rigid segment, a few mm in gait data, and camera noise), or
  /// 2 % of the mean distance (skin sliding over a long segment grows with its length; more
  /// would let a knee and a shoulder, 900 mm apart, keep their distance through a gait cycle).
  double rigid_abs_mm = 5, rigid_rel = 0.02;
  /// A cluster joins the tree only through a joint whose nearest markers' distance spreads by
  /// at most this (mm): beyond it, nothing on the body holds the cluster (a sync marker, a
  /// wheelchair, a box), and it is left out.
  double max_joint_spread_mm = 150;
  /// Rows sampled, evenly, for the distances (the cost is pairs × rows).
  index_type max_rows = 2000;
};

/// One rigid cluster of the proposal: its markers and the largest spread of their pairwise
/// distances (mm; 0 for one marker).
struct proposed_cluster {
  std::string segment;
  std::vector<std::string> markers;
  double spread_mm = 0;
};

struct proposal {
  skeleton_template proposed;             ///< parents before children, root first
  std::vector<proposed_cluster> clusters; ///< in the order of the template's segments
  /// Points of the take not in the template, each with why ("model output (angle)", "never
  /// seen", "seen in only 7 frames", "duplicate label", "seen with no other marker").
  std::vector<std::pair<std::string, std::string>> left_out;
  std::string report; ///< the human-readable account: left out, clusters, joints, body frame
};

namespace detail {

inline std::string propose_mm(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", v);
  return text;
}

/// The half-width of the central 90 % of `d` (reordered): robust to 5 % of outliers (a label
/// swap, spikes), yet not blind to a joint that moves in a fifth of the frames as the median
/// absolute deviation is.
inline double central_spread(std::vector<double>& d) {
  const auto n = d.size();
  const auto lo = static_cast<std::ptrdiff_t>(std::floor(0.05 * double(n - 1)));
  const auto hi = static_cast<std::ptrdiff_t>(std::ceil(0.95 * double(n - 1)));
  std::nth_element(d.begin(), d.begin() + lo, d.end());
  const double a = d[static_cast<std::size_t>(lo)];
  std::nth_element(d.begin() + lo, d.begin() + hi, d.end());
  return (d[static_cast<std::size_t>(hi)] - a) / 2;
}

} // namespace detail

/// Proposes a template for `take` (see the file comment and docs/reference/skeleton_propose.md).
/// Throws gapless::invalid_argument when fewer than three markers are seen in
/// `options.min_frames` frames. O(markers² × min(frames, max_rows)).
template <std::floating_point Real>
proposal propose_template(const clip<Real>& take, const propose_options& options = {}) {
  using gapless::detail::expects;
  using vec = Eigen::Vector3d;
  const double inf = std::numeric_limits<double>::infinity();
  proposal out;

  // The markers: positions of physical markers, one per label, seen often enough.
  std::vector<index_type> column;
  std::vector<std::string> labels;
  for (index_type m = 0; m < take.markers(); ++m) {
    const auto& name = take.marker_name(m);
    if (take.role(m) != point_role::marker) {
      out.left_out.emplace_back(name, take.is_position(m) ? "virtual marker (computed from others)"
                                                          : "model output (" + std::string(to_string(take.role(m))) + ")");
      continue;
    }
    const auto label = markers::marker_label(name);
    if (std::find(labels.begin(), labels.end(), label) != labels.end()) {
      out.left_out.emplace_back(name, "duplicate label " + label + " (calibrate matches markers by label, without the subject)");
      continue;
    }
    index_type seen = 0;
    for (index_type r = 0; r < take.frames(); ++r) seen += take.is_gap(r, m) ? 0 : 1;
    if (seen < options.min_frames) {
      out.left_out.emplace_back(name, seen == 0 ? "never seen" : "seen in only " + std::to_string(seen) + " frames");
      continue;
    }
    column.push_back(m);
    labels.push_back(label);
  }
  expects(column.size() >= 3, [&] {
    return "propose_template: the take has " + std::to_string(column.size()) + " markers seen in at least " +
           std::to_string(options.min_frames) + " frames; a skeleton needs at least 3 (model outputs and virtual points do not count)";
  });

  // Sampled rows, gathered once: positions (double) and whether each is seen.
  const index_type stride = std::max<index_type>(1, (take.frames() + options.max_rows - 1) / std::max<index_type>(1, options.max_rows));
  std::vector<index_type> rows;
  for (index_type r = 0; r < take.frames(); r += stride) rows.push_back(r);
  const auto n = column.size();
  const auto nr = rows.size();
  Eigen::Matrix<double, 3, Eigen::Dynamic> at(3, static_cast<Eigen::Index>(n * nr));
  std::vector<char> seen(n * nr, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < nr; ++k) {
      const auto col = static_cast<Eigen::Index>(i * nr + k);
      at.col(col) = take.position(rows[k], column[i]).template cast<double>();
      seen[i * nr + k] = at.col(col).allFinite() ? 1 : 0;
    }

  // Every pair: the mean and the spread of its distance over the rows where both are seen.
  std::vector<double> mean(n * n, inf), spread(n * n, inf);
  std::vector<double> d;
  d.reserve(nr);
  for (std::size_t i = 0; i < n; ++i) {
    mean[i * n + i] = spread[i * n + i] = 0;
    for (std::size_t j = i + 1; j < n; ++j) {
      d.clear();
      for (std::size_t k = 0; k < nr; ++k)
        if (seen[i * nr + k] && seen[j * nr + k])
          d.push_back((at.col(static_cast<Eigen::Index>(i * nr + k)) - at.col(static_cast<Eigen::Index>(j * nr + k))).norm());
      if (static_cast<index_type>(d.size()) < options.min_frames) continue;
      double sum = 0;
      for (double x : d) sum += x;
      mean[i * n + j] = mean[j * n + i] = sum / double(d.size());
      spread[i * n + j] = spread[j * n + i] = detail::central_spread(d);
    }
  }
  auto tolerance = [&](std::size_t i, std::size_t j) { return std::max(options.rigid_abs_mm, options.rigid_rel * mean[i * n + j]); };

  // Complete-linkage clusters: merge the two clusters whose worst pair (spread / tolerance) is
  // smallest, while it is at most 1 (every pair rigid); ties to the earliest clusters.
  std::vector<std::vector<std::size_t>> clusters(n);
  for (std::size_t i = 0; i < n; ++i) clusters[i] = {i};
  std::vector<double> link(n * n, inf); // between clusters, by their first slot
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      if (i != j && std::isfinite(spread[i * n + j])) link[i * n + j] = spread[i * n + j] / tolerance(i, j);
  std::vector<char> alive(n, 1);
  for (;;) {
    double best = inf;
    std::size_t a = 0, b = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        if (alive[i] && alive[j] && link[i * n + j] < best) {
          best = link[i * n + j];
          a = i;
          b = j;
        }
    if (!(best <= 1)) break;
    clusters[a].insert(clusters[a].end(), clusters[b].begin(), clusters[b].end());
    std::sort(clusters[a].begin(), clusters[a].end());
    alive[b] = 0;
    for (std::size_t c = 0; c < n; ++c) link[a * n + c] = link[c * n + a] = std::max(link[a * n + c], link[b * n + c]);
    link[a * n + a] = inf;
  }
  std::vector<std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < n; ++i)
    if (alive[i]) groups.push_back(clusters[i]);
  std::sort(groups.begin(), groups.end());
  const auto g = groups.size();

  // The reference row, as calibrate chooses it: the earliest seeing the most markers.
  index_type ref = 0;
  {
    index_type most = -1;
    for (index_type r = 0; r < take.frames(); ++r) {
      index_type count = 0;
      for (auto c : column) count += take.is_gap(r, c) ? 0 : 1;
      if (count > most) {
        most = count;
        ref = r;
      }
    }
  }
  auto ref_seen = [&](std::size_t i) { return !take.is_gap(ref, column[i]); };
  auto ref_at = [&](std::size_t i) { return vec(take.position(ref, column[i]).template cast<double>()); };

  // Each cluster with three markers seen in the reference row: its motion from there to every
  // sampled row (NaN where fewer than three are seen).
  using motion_t = geometry::rigid_transform<double>;
  std::vector<std::vector<motion_t>> motion(g);
  {
    motion_t none;
    none.rotation.setConstant(inf);
    Eigen::Matrix<double, 3, Eigen::Dynamic> from, to;
    for (std::size_t c = 0; c < g; ++c) {
      std::vector<std::size_t> usable;
      for (auto i : groups[c])
        if (ref_seen(i)) usable.push_back(i);
      if (usable.size() < 3) continue;
      motion[c].assign(nr, none);
      for (std::size_t k = 0; k < nr; ++k) {
        Eigen::Index both = 0;
        for (auto i : usable) both += seen[i * nr + k];
        if (both < 3) continue;
        from.resize(3, both);
        to.resize(3, both);
        Eigen::Index b = 0;
        for (auto i : usable)
          if (seen[i * nr + k]) {
            from.col(b) = ref_at(i);
            to.col(b++) = at.col(static_cast<Eigen::Index>(i * nr + k));
          }
        motion[c][k] = geometry::fit_rigid<double>(from, to);
      }
    }
  }
  // How well a ball joint explains marker j's motion in cluster c's frame: the RMS distance of
  // its path there from the best sphere, plus 1 % of the sphere's radius (mm); infinite when c
  // has no frame or j is seen in too few rows.
  auto sphere_residual = [&](std::size_t c, std::size_t j) {
    if (motion[c].empty()) return inf;
    std::vector<vec> path;
    for (std::size_t k = 0; k < nr; ++k)
      if (seen[j * nr + k] && std::isfinite(motion[c][k].rotation(0, 0)))
        path.push_back(motion[c][k].inverse()(at.col(static_cast<Eigen::Index>(j * nr + k))));
    if (static_cast<index_type>(path.size()) < options.min_frames) return inf;
    vec mid = vec::Zero();
    for (const auto& q : path) mid += q;
    mid /= double(path.size());
    // |q − c|² = r²: linear in (c, r² − |c|²) about the mean.
    Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
    Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
    for (const auto& q : path) {
      const vec u = q - mid;
      const Eigen::Vector4d row(2 * u(0), 2 * u(1), 2 * u(2), 1);
      normal += row * row.transpose();
      rhs += row * u.squaredNorm();
    }
    const Eigen::Vector4d x = normal.ldlt().solve(rhs);
    const vec centre = x.head<3>();
    const double r2 = x(3) + centre.squaredNorm();
    if (!(r2 > 0) || !x.allFinite()) return inf;
    const double r = std::sqrt(r2);
    double sum = 0;
    for (const auto& q : path) {
      const double off = (q - mid - centre).norm() - r;
      sum += off * off;
    }
    // A nearer centre wins a tie (a noise-free chin turns on a sphere about the neck and about the
    // jaw's hinge alike): 1 mm per 100 mm of radius.
    return std::sqrt(sum / double(path.size())) + 0.01 * r;
  };

  // Between two clusters, the pair of markers that keeps its distance best (the smallest spread;
  // ties, the nearer pair): the joint's centre rule comes from it. The cost of the joint: where
  // one cluster has a frame, how far the other's markers are from moving on a sphere in it (the
  // best of them; a ball joint explains its relative motion when that is small); else the pair's
  // distance spread (the markers next to a joint keep their distance whatever it does).
  struct bridge {
    std::size_t from = 0, to = 0; // markers
    double cost = std::numeric_limits<double>::infinity();
    std::string by;               // "sphere fit of M in C" or "distance spread"
  };
  auto nearest = [&](std::size_t ga, std::size_t gb) {
    bridge e;
    double steadiest = inf, closest = inf;
    for (auto i : groups[ga])
      for (auto j : groups[gb])
        if (spread[i * n + j] < steadiest || (spread[i * n + j] == steadiest && mean[i * n + j] < closest)) {
          steadiest = spread[i * n + j];
          closest = mean[i * n + j];
          e.from = i;
          e.to = j;
        }
    e.cost = steadiest;
    e.by = "distance spread";
    for (const auto& [c, other] : {std::pair{ga, gb}, std::pair{gb, ga}})
      for (auto j : groups[other])
        if (const double r = sphere_residual(c, j); r < e.cost || e.by == "distance spread") {
          if (!std::isfinite(r)) continue;
          e.cost = e.by == "distance spread" ? r : std::min(e.cost, r);
          e.by = "sphere fit";
        }
    return e;
  };

  // Every two clusters' steadiest pair; clusters joined by a joint of at most max_joint_spread_mm
  // form the body's components, and the body is the component with the most markers (a box or
  // a wheelchair beside a person is another).
  std::vector<bridge> between(g * g);
  for (std::size_t x = 0; x < g; ++x)
    for (std::size_t y = x + 1; y < g; ++y) between[x * g + y] = between[y * g + x] = nearest(x, y);
  std::vector<std::size_t> component(g);
  for (std::size_t c = 0; c < g; ++c) component[c] = c;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t x = 0; x < g; ++x)
      for (std::size_t y = 0; y < g; ++y)
        if (x != y && between[x * g + y].cost <= options.max_joint_spread_mm && component[y] > component[x]) {
          component[y] = component[x];
          changed = true;
        }
  }
  std::vector<std::size_t> markers_in(g, 0);
  for (std::size_t c = 0; c < g; ++c) markers_in[component[c]] += groups[c].size();
  const auto body_component = static_cast<std::size_t>(std::max_element(markers_in.begin(), markers_in.end()) - markers_in.begin());

  // The root: the cluster of the body with the most markers; ties, the one nearest the centroid.
  // (The middle of the tree, or the cluster that moves least about the body, put the trunk there
  // on the signer but moved the shared recordings' calibrations both ways, Sample_Jump2 from 3.4
  // to 38.7 mm RMS: docs/reference/skeleton_propose.md.)
  vec centroid = vec::Zero();
  int centroid_n = 0;
  for (std::size_t c = 0; c < g; ++c)
    for (auto i : groups[c])
      if (component[c] == body_component && ref_seen(i)) {
        centroid += ref_at(i);
        ++centroid_n;
      }
  centroid /= std::max(1, centroid_n);
  std::size_t root = g;
  double root_distance = inf;
  for (std::size_t c = 0; c < g; ++c) {
    if (component[c] != body_component) continue;
    vec sum = vec::Zero();
    int k = 0;
    for (auto i : groups[c])
      if (ref_seen(i)) {
        sum += ref_at(i);
        ++k;
      }
    const double distance = k > 0 ? (sum / k - centroid).norm() : inf;
    if (root == g || groups[c].size() > groups[root].size() || (groups[c].size() == groups[root].size() && distance < root_distance)) {
      root = c;
      root_distance = distance;
    }
  }

  // Prim's minimum spanning tree from the root; the order of joining is parents before children.
  std::vector<bridge> to_tree(g);
  std::vector<long> parent(g, long(root));
  std::vector<char> in_tree(g, 0);
  std::vector<std::size_t> order{root};
  in_tree[root] = 1;
  parent[root] = -1;
  for (std::size_t c = 0; c < g; ++c)
    if (c != root) to_tree[c] = between[root * g + c];
  for (;;) {
    std::size_t next = g;
    for (std::size_t c = 0; c < g; ++c)
      if (!in_tree[c] && to_tree[c].cost <= options.max_joint_spread_mm && (next == g || to_tree[c].cost < to_tree[next].cost)) next = c;
    if (next == g) break;
    in_tree[next] = 1;
    order.push_back(next);
    for (std::size_t c = 0; c < g; ++c)
      if (!in_tree[c] && between[next * g + c].cost < to_tree[c].cost) {
        to_tree[c] = between[next * g + c];
        parent[c] = long(next);
      }
  }
  for (std::size_t c = 0; c < g; ++c)
    if (!in_tree[c])
      for (auto i : groups[c])
        out.left_out.emplace_back(take.marker_name(column[i]),
                                  std::isfinite(to_tree[c].cost)
                                      ? "moves freely of the body (its cluster's best joint to it: a distance spread of " +
                                            detail::propose_mm(to_tree[c].cost) + " mm; a separate object?)"
                                      : "seen with no marker of the body in " + std::to_string(options.min_frames) + " frames");

  // The body frame rule: up from the take's vertical axis; left and right the extremes along the
  // horizontal principal axis of the markers seen in the reference row (the whole body's: a
  // root cluster can be a hand), lower and upper the extremes along the vertical.
  const auto vertical = markers::detect_vertical(take);
  vec up = vec::Zero();
  up(static_cast<int>(vertical.vertical)) = 1;
  std::vector<std::size_t> placed;
  for (auto c : order)
    for (auto i : groups[c])
      if (ref_seen(i)) placed.push_back(i);
  expects(placed.size() >= 2, [&] {
    return "propose_template: only " + std::to_string(placed.size()) + " marker of the tree is seen in the reference row " +
           std::to_string(ref) + "; a body frame needs two";
  });
  vec across = vec::Zero();
  {
    const vec e1 = up.unitOrthogonal(), e2 = up.cross(e1);
    vec mid = vec::Zero();
    for (auto i : placed) mid += ref_at(i);
    mid /= double(placed.size());
    double sxx = 0, sxy = 0, syy = 0;
    for (auto i : placed) {
      const vec p = ref_at(i) - mid;
      const double x = p.dot(e1), y = p.dot(e2);
      sxx += x * x;
      sxy += x * y;
      syy += y * y;
    }
    const double angle = 0.5 * std::atan2(2 * sxy, sxx - syy); // the major axis of the 2 × 2 covariance
    across = std::cos(angle) * e1 + std::sin(angle) * e2;
    if (across.sum() < 0) across = -across; // a fixed sign; which side is the subject's right is not known
  }
  std::size_t left = placed.front(), right = left, lower = left, upper = left;
  for (auto i : placed) {
    const vec p = ref_at(i);
    if (p.dot(across) < ref_at(left).dot(across)) left = i;
    if (p.dot(across) > ref_at(right).dot(across)) right = i;
    if (p.dot(up) < ref_at(lower).dot(up)) lower = i;
    if (p.dot(up) > ref_at(upper).dot(up)) upper = i;
  }
  Eigen::Matrix3d body; // the body frame this rule gives, for the saddles' axes
  {
    const vec x = (ref_at(right) - ref_at(left)).normalized();
    vec z = ref_at(upper) - ref_at(lower);
    z = (z - x * x.dot(z)).normalized();
    body.col(0) = x;
    body.col(1) = z.cross(x);
    body.col(2) = z;
  }
  const auto name_of = [&](std::size_t i) { return take.marker_name(column[i]); };

  std::size_t placed_total = 0;
  for (auto c : order) placed_total += groups[c].size();

  // The segments.
  auto& t = out.proposed;
  t.name = "proposed";
  std::vector<std::string> segment_name(g);
  std::vector<std::size_t> children(g, 0);
  for (auto c : order)
    if (parent[c] >= 0) ++children[static_cast<std::size_t>(parent[c])];
  std::string joints;
  for (auto c : order) {
    // Named after its first marker, as a BVH joint may be named (letters, digits, '_'), once.
    std::string name = labels[groups[c].front()];
    for (char& ch : name)
      if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    if (std::find(segment_name.begin(), segment_name.end(), name) != segment_name.end()) name += "_" + std::to_string(c + 1);
    segment_name[c] = name;
    segment_template s;
    s.name = segment_name[c];
    for (auto i : groups[c]) s.markers.push_back(name_of(i));
    double worst = 0;
    for (auto i : groups[c])
      for (auto j : groups[c]) worst = std::max(worst, i == j ? 0.0 : spread[i * n + j]);
    out.clusters.push_back({s.name, s.markers, worst});
    if (parent[c] < 0) {
      s.kind = "free";
      s.centre = s.markers;
      s.functional = false;
      joints += "  " + s.name + ": root (free), the cluster with the most markers (" + std::to_string(groups[c].size()) +
                (g > 1 ? ", nearest the centroid among equals" : "") + ")\n";
      t.segments.push_back(std::move(s));
      continue;
    }
    const auto p = static_cast<std::size_t>(parent[c]);
    const auto& e = to_tree[c];
    const bool from_parent = std::find(groups[p].begin(), groups[p].end(), e.from) != groups[p].end();
    const std::size_t parent_marker = from_parent ? e.from : e.to, child_marker = from_parent ? e.to : e.from;
    s.parent = segment_name[p];
    s.functional = true;
    const bool single = groups[c].size() == 1;
    // One marker at its own joint centre could not move; the parent's marker of the pair is the
    // fallback centre then (a finger's middle marker turning about its knuckle marker).
    s.centre = {name_of(single ? parent_marker : child_marker)};
    std::string why = "joint cost " + detail::propose_mm(e.cost) + " mm (" + e.by + "), steadiest pair " + name_of(parent_marker) +
                      "–" + name_of(child_marker) + ", centre rule " + s.centre.front();
    // Two axes across the bone from the parent's marker of the pair to the child's, in the body
    // frame of the reference pose: a saddle that bends the bone both ways and does not twist.
    auto across_bone = [&] {
      vec bone = vec::Zero();
      if (ref_seen(parent_marker) && ref_seen(child_marker)) bone = body.transpose() * (ref_at(child_marker) - ref_at(parent_marker));
      if (!(bone.norm() > 0)) bone = vec(0, 0, -1);
      bone.normalize();
      Eigen::Index least = 0;
      bone.cwiseAbs().minCoeff(&least);
      const vec a1 = bone.cross(vec::Unit(least)).normalized(), a2 = bone.cross(a1).normalized();
      return std::vector<body_direction>{{a1(0), a1(1), a1(2)}, {a2(0), a2(1), a2(2)}};
    };
    if (single && children[c] == 0) {
      // One marker cannot decide a twist, and calibrate needs two markers under a ball joint:
      // a saddle, its two axes across the bone in the reference pose.
      s.kind = "saddle";
      s.axes = across_bone();
      why += "; saddle (one marker cannot decide a twist), axes across the bone";
    } else {
      s.kind = "ball";
    }
    if (!single && groups[p].size() == 1) {
      // A one-marker parent (an elbow marker) has no frame of its own: a joint fixed in it would
      // keep the child at one distance from the grandparent's joint (the hand from the shoulder).
      // A segment without markers between them (the forearm) turns about the parent's marker.
      segment_template bend;
      bend.name = s.name + "_link";
      bend.parent = s.parent;
      bend.kind = "saddle";
      bend.centre = {name_of(parent_marker)};
      bend.functional = false;
      bend.axes = across_bone();
      joints += "  " + bend.name + " on " + bend.parent + ": saddle without markers, centre rule " + name_of(parent_marker) +
                " (the parent carries one marker: a link that turns about it)\n";
      s.parent = bend.name;
      t.segments.push_back(std::move(bend));
    }
    joints += "  " + s.name + " on " + s.parent + ": " + s.kind + ", " + why + "\n";
    t.segments.push_back(std::move(s));
  }
  t.frame = {{name_of(left)}, {name_of(right)}, {name_of(lower)}, {name_of(upper)}};

  // The report.
  std::string& r = out.report;
  r += "proposed a template from " + std::to_string(order.size()) + " rigid clusters of " + std::to_string(placed_total) +
       " markers (a pair is rigid when its distance spreads by at most " + detail::propose_mm(options.rigid_abs_mm) + " mm or " +
       detail::propose_mm(100 * options.rigid_rel) + " % of its length; spread: half the central 90 % range)\n";
  if (!out.left_out.empty()) {
    r += "left out " + std::to_string(out.left_out.size()) + " points:\n";
    for (const auto& [name, reason] : out.left_out) r += "  " + name + ": " + reason + "\n";
  }
  r += "clusters:\n";
  for (const auto& c : out.clusters) {
    std::string list;
    for (const auto& m : c.markers) list += (list.empty() ? "" : " ") + m;
    r += "  " + c.segment + ": " + list + (c.markers.size() > 1 ? " (largest spread " + detail::propose_mm(c.spread_mm) + " mm)" : "") + "\n";
  }
  r += "joints:\n" + joints;
  r += "body frame: up " + std::string(1, "xyz"[static_cast<int>(vertical.vertical)]) + " (" + vertical.reason + "), left " +
       name_of(left) + ", right " + name_of(right) + " (the horizontal principal axis in reference row " + std::to_string(ref) +
       "; left and right may be swapped: check them), lower " + name_of(lower) + ", upper " + name_of(upper) + "\n";
  return out;
}

} // namespace gapless::skeleton
