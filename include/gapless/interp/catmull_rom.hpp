// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Catmull–Rom splines: the 1-D cardinal spline over (t, x) and the parametric Catmull–Rom
/// curve through points in R^Dim (uniform, centripetal, chordal).

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "gapless/core/error.hpp"
#include "gapless/interp/concepts.hpp"
#include "gapless/interp/detail/hermite_interpolant.hpp"
#include "gapless/interp/detail/knots.hpp"

namespace gapless::interp {

namespace detail {

/// The slope rule of the 1-D `catmull_rom` (the cardinal spline; see `catmull_rom`).
template <std::floating_point Real>
struct catmull_rom_rule {
  struct options {
    /// Cardinal-spline tension c in [0, 1]: the slopes are scaled by 1 − c.
    Real tension = 0;
  };
  /// A piece between knots i and i+1 depends only on knots i−1 … i+2 (a knot's slope comes from its two neighbours):
  /// gap fillers build it over this many valid knots on each side of a gap and get the same
  /// values as over the whole recording.
  static constexpr std::size_t support_radius = 2;
  static constexpr const char* name = "catmull_rom";

  static std::vector<Real> slopes(const std::vector<Real>& t, const std::vector<Real>& x, const options& o) {
    gapless::detail::expects(o.tension >= Real(0) && o.tension <= Real(1), [&] {
      return std::string(name) + ": tension " + number(o.tension) + " is outside [0, 1]";
    });
    const Real scale = Real(1) - o.tension;
    const std::size_t n = t.size();
    std::vector<Real> m(n);
    m[0] = scale * ((x[1] - x[0]) / (t[1] - t[0]));
    for (std::size_t i = 1; i + 1 < n; ++i) m[i] = scale * ((x[i + 1] - x[i - 1]) / (t[i + 1] - t[i - 1]));
    m[n - 1] = scale * ((x[n - 1] - x[n - 2]) / (t[n - 1] - t[n - 2]));
    return m;
  }
};

} // namespace detail

/// Cardinal (Catmull–Rom when `tension` = 0) cubic Hermite interpolant on non-uniform knots
/// (E. Catmull & R. Rom, "A class of local interpolating splines", 1974; the tangent
/// ½(P[i+1] − P[i−1]) of the thesis, eq. 2.5–2.6, on uniform knots). Interior slopes
///   m_i = (1 − tension)·(x[i+1] − x[i−1]) / (t[i+1] − t[i−1]),
/// end slopes the one-sided differences (1 − tension)·(x[1] − x[0]) / (t[1] − t[0]) and
/// (1 − tension)·(x[n−1] − x[n−2]) / (t[n−1] − t[n−2]). The one-sided end slope is chosen
/// because it needs no data beyond the ends and keeps tension 0 exact on straight lines (a
/// phantom point reflected through the end would give the same slope). Tension 1 gives zero
/// slopes everywhere. The interpolant is C¹, local (each slope sees two neighbours) and not
/// monotone. With 2 knots and tension 0 it is the straight line.
/// Preconditions: n ≥ 2 finite values at strictly increasing finite knots, 0 ≤ tension ≤ 1
/// (checked). Complexity: O(n) to build, O(log n) per point, O(n + m) for m sorted points.
template <std::floating_point Real = double>
using catmull_rom = detail::hermite_interpolant<Real, detail::catmull_rom_rule<Real>>;

/// How a `catmull_rom_curve` spaces its knots in the curve parameter: the knot gap between
/// P[i] and P[i+1] is |P[i+1] − P[i]|^α (Yuksel, Schaefer & Keyser, "Parameterization and
/// applications of Catmull–Rom curves", Computer-Aided Design 43(7), 2011).
enum class catmull_rom_parameterization {
  uniform,     ///< α = 0: every gap is 1 (the classic Catmull–Rom curve).
  centripetal, ///< α = ½: no cusps or self-intersections inside a segment (Boost's default).
  chordal,     ///< α = 1: gaps equal to the chord lengths.
};

/// What a `catmull_rom_curve` uses as the missing neighbour before P[0] and after P[n−1].
enum class catmull_rom_ends {
  /// Boost.Math 1.74 `catmull_rom` with `closed = false`: an open curve from P[0] to P[n−1]
  /// whose first segment sees P[n−1] as the point before P[0] and whose last segment sees P[0]
  /// as the point after P[n−1]. Right for nearly closed paths; for an open path the end
  /// tangents then depend on the far end.
  wrap_around,
  /// Boost.Math 1.74 `catmull_rom` with `closed = true`: as `wrap_around`, plus the closing
  /// segment from P[n−1] back to P[0].
  closed,
  /// Open curve with phantom points reflected through the ends, P[−1] = 2P[0] − P[1] and
  /// P[n] = 2P[n−1] − P[n−2]: the end tangents use only nearby points (a marker path).
  reflected,
};

/// Catmull–Rom curve through points P[0..n−1] in R^Dim, evaluated by the Barry–Goldman
/// pyramid (P. J. Barry & R. N. Goldman, "A recursive evaluation algorithm for a class of
/// Catmull–Rom splines", SIGGRAPH 1988) with knots s[i+1] = s[i] + |P[i+1] − P[i]|^α, s at
/// P[0] equal to 0 — the semantics of Boost.Math 1.74 `boost::math::catmull_rom`
/// (boost/math/interpolators/catmull_rom.hpp), including its end handling (`catmull_rom_ends`).
/// On segment [s_1, s_2] with neighbours P_0..P_3 at s_0..s_3:
///   A_k = lerp of P_{k−1}, P_k over [s_{k−1}, s_k];  B_1 = lerp of A_1, A_2 over [s_0, s_2];
///   B_2 = lerp of A_2, A_3 over [s_1, s_3];          C = lerp of B_1, B_2 over [s_1, s_2],
/// each lerp ((b − s)·Y + (s − a)·Z)/(b − a); `prime` and `double_prime` differentiate the
/// pyramid level by level. The curve is C¹ and passes through every point (`parameter_at_point`).
/// Outside [0, max_parameter()] the end segments are extended (Boost throws there).
/// Preconditions (checked): finite points; at least 4 points for `wrap_around` and `closed`
/// (as Boost), 2 for `reflected`; every knot gap |ΔP|^α, including the wrap-around ones that
/// the chosen ends use, at least machine epsilon (as Boost: coincident consecutive points
/// are rejected unless α = 0).
/// Complexity: O(n) to build, O(log n) per evaluation.
template <std::floating_point Real = double, int Dim = 3>
class catmull_rom_curve {
  static_assert(Dim > 0, "catmull_rom_curve: Dim is the fixed dimension of the points (1, 2, 3, ...)");

public:
  using value_type = Real;
  using point = Eigen::Matrix<Real, Dim, 1>;
  struct options {
    catmull_rom_parameterization parameterization = catmull_rom_parameterization::centripetal;
    catmull_rom_ends ends = catmull_rom_ends::wrap_around;
  };
  static constexpr const char* name = "catmull_rom_curve";

  explicit catmull_rom_curve(std::vector<point> points, options o = {}) : count_(points.size()), ends_(o.ends) {
    using std::to_string;
    const std::size_t n = points.size();
    const std::size_t minimum = o.ends == catmull_rom_ends::reflected ? 2 : 4;
    gapless::detail::expects(n >= minimum, [&] {
      return std::string(name) + ": needs at least " + to_string(minimum) + " points for these ends, got " +
             to_string(n);
    });
    for (std::size_t i = 0; i < n; ++i)
      for (int j = 0; j < Dim; ++j)
        gapless::detail::expects(std::isfinite(points[i][j]), [&] {
          return std::string(name) + ": point P[" + to_string(i) + "] has coordinate " + to_string(j) + " = " +
                 detail::number(points[i][j]) + ", which is not finite";
        });
    // Extended points, laid out as Boost does: [before, P[0], ..., P[n−1], after, after2].
    pts_.resize(n + 3);
    for (std::size_t i = 0; i < n; ++i) pts_[i + 1] = points[i];
    if (o.ends == catmull_rom_ends::reflected) {
      pts_[0] = Real(2) * points[0] - points[1];
      pts_[n + 1] = Real(2) * points[n - 1] - points[n - 2];
      pts_[n + 2] = Real(2) * pts_[n + 1] - points[n - 1];
    } else {
      pts_[0] = points[n - 1];
      pts_[n + 1] = points[0];
      pts_[n + 2] = points[1];
    }
    const Real alpha = o.parameterization == catmull_rom_parameterization::uniform       ? Real(0)
                       : o.parameterization == catmull_rom_parameterization::centripetal ? Real(0.5)
                                                                                          : Real(1);
    s_.assign(n + 3, Real(0));
    for (std::size_t i = 0; i < n + 3; ++i) {
      if (i == 1) continue; // s at P[0] is 0
      const std::size_t a = i == 0 ? 0 : i - 1, b = i == 0 ? 1 : i;
      const Real gap = std::pow((pts_[b] - pts_[a]).squaredNorm(), alpha / Real(2));
      gapless::detail::expects(gap >= std::numeric_limits<Real>::epsilon() && std::isfinite(gap), [&] {
        return std::string(name) + ": the knot gap " + detail::number(gap) + " between " + describe(a) + " and " +
               describe(b) + " is below machine epsilon or not finite (coincident consecutive points?); expected distinct points";
      });
      s_[i] = i == 0 ? -gap : s_[i - 1] + gap;
    }
    max_s_ = o.ends == catmull_rom_ends::closed ? s_[n + 1] : s_[n];
  }

  /// The curve parameter at the last point (open) or back at P[0] (closed).
  Real max_parameter() const noexcept { return max_s_; }
  /// The curve parameter at which the curve passes through P[i].
  Real parameter_at_point(std::size_t i) const noexcept { return s_[i + 1]; }
  /// The points the curve was built from.
  std::span<const point> points() const noexcept { return std::span<const point>(pts_).subspan(1, count_); }

  point operator()(Real s) const { return at(s).value; }
  point prime(Real s) const { return at(s).first; }
  point double_prime(Real s) const { return at(s).second; }

private:
  struct jet {
    point value, first, second;
  };

  std::string describe(std::size_t extended) const {
    const std::size_t n = count_;
    if (extended >= 1 && extended <= n) return "P[" + std::to_string(extended - 1) + "]";
    return ends_ == catmull_rom_ends::reflected ? "the reflected end point"
                                                : "P[" + std::to_string(extended == 0 ? n - 1 : extended - n - 1) +
                                                      "] (wrapping around)";
  }

  /// One pyramid step: ((b − s)·Y + (s − a)·Z)/(b − a) and its first two derivatives in s.
  static jet blend(const jet& y, const jet& z, Real a, Real b, Real s) {
    const Real inverse = Real(1) / (b - a), left = (b - s) * inverse, right = (s - a) * inverse;
    return {left * y.value + right * z.value,
            left * y.first + right * z.first + inverse * (z.value - y.value),
            left * y.second + right * z.second + Real(2) * inverse * (z.first - y.first)};
  }

  jet at(Real s) const {
    const std::size_t first = 1, last = ends_ == catmull_rom_ends::closed ? count_ : count_ - 1;
    // Segment i holds s_[i] <= s < s_[i+1]; points outside use the end segments.
    const auto it = std::upper_bound(s_.begin() + static_cast<std::ptrdiff_t>(first),
                                     s_.begin() + static_cast<std::ptrdiff_t>(last + 1), s);
    const std::size_t i =
        std::clamp<std::size_t>(static_cast<std::size_t>(it - s_.begin()), first + 1, last + 1) - 1;
    const point zero = point::Zero();
    auto constant = [&](std::size_t k) { return jet{pts_[k], zero, zero}; };
    const jet a1 = blend(constant(i - 1), constant(i), s_[i - 1], s_[i], s);
    const jet a2 = blend(constant(i), constant(i + 1), s_[i], s_[i + 1], s);
    const jet a3 = blend(constant(i + 1), constant(i + 2), s_[i + 1], s_[i + 2], s);
    const jet b1 = blend(a1, a2, s_[i - 1], s_[i + 1], s);
    const jet b2 = blend(a2, a3, s_[i], s_[i + 2], s);
    return blend(b1, b2, s_[i], s_[i + 1], s);
  }

  std::size_t count_;
  catmull_rom_ends ends_;
  std::vector<point> pts_;
  std::vector<Real> s_;
  Real max_s_ = 0;
};

} // namespace gapless::interp
