// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <gapless/fill.hpp>
#include <gapless/interp.hpp>
#include <gapless/instances.hpp> // the heavy entry points, compiled once (tests/instances_*.cpp)

#include "test_support.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

using Index = gapless::index_type;
using gapless::axis;
using gapless::clip;
using gapless::fill::channelwise;
using gapless::fill::edge_policy;
using gapless::fill::fill_gaps;
using gapless::fill::gap_outcome;
using gapless::testing::valid_samples_unchanged;

namespace {

template <class Real>
constexpr Real nan_v = std::numeric_limits<Real>::quiet_NaN();

/// Three markers on smooth, different paths; 200 frames at 100 Hz.
template <class Real>
clip<Real> smooth_clip(Index frames = 200) {
  clip<Real> c({"LWRA", "LFIN", "CLAV"}, frames, {100.0, 1});
  for (Index m = 0; m < 3; ++m)
    for (Index r = 0; r < frames; ++r) {
      const double s = static_cast<double>(r) / 100.0;
      c.set_position(r, m,
                     {static_cast<Real>(100.0 * std::sin(2.0 * s + double(m))),
                      static_cast<Real>(50.0 * std::cos(3.0 * s) + 10.0 * double(m)),
                      static_cast<Real>(800.0 + 30.0 * s * s)});
    }
  return c;
}

template <class Real>
void cut(clip<Real>& c, Index m, Index begin, Index end) {
  for (Index r = begin; r < end; ++r) c.set_gap(r, m);
}


template <class Real>
bool all_valid(const clip<Real>& c, Index m, Index begin, Index end) {
  for (Index r = begin; r < end; ++r)
    if (c.is_gap(r, m)) return false;
  return true;
}

template <class Real>
bool all_gap(const clip<Real>& c, Index m, Index begin, Index end) {
  for (Index r = begin; r < end; ++r)
    if (!c.is_gap(r, m)) return false;
  return true;
}

template <class Method, class Real>
void check_method_contract(const clip<Real>& truth) {
  auto raw = truth;
  cut(raw, 0, 40, 52);   // interior
  cut(raw, 1, 0, 5);     // leading
  cut(raw, 1, 100, 103); // interior
  cut(raw, 2, 190, 200); // trailing
  const auto [filled, report] = fill_gaps(raw, Method{}, {.max_gap_frames = 30});
  CHECK(valid_samples_unchanged(raw, filled));
  CHECK(all_valid(filled, 0, 40, 52));
  CHECK(all_valid(filled, 1, 100, 103));
  CHECK(all_gap(filled, 1, 0, 5));    // edges are left by default
  CHECK(all_gap(filled, 2, 190, 200));
  CHECK(report.filled_gaps() == 2);
  CHECK(report.left_gaps() == 2);
  CHECK(report.filled_frames() == 15);
  CHECK(report.left_frames() == 15);
  // A smooth path over a 12-frame gap is rebuilt to about a millimetre by every method but
  // linear (pchip is the least accurate of them here, at 0.65 mm).
  INFO("method: ", Method::name);
  double worst = 0;
  for (Index r = 40; r < 52; ++r) worst = std::max(worst, double((filled.position(r, 0) - truth.position(r, 0)).norm()));
  CHECK(worst < (std::string(Method::name) == "linear" ? 5.0 : 1.0));
}

} // namespace

TEST_CASE_TEMPLATE("fill_gaps: every channel-wise method keeps valid samples and fills what it may", Real, float,
                   double) {
  const auto truth = smooth_clip<Real>();
  namespace interp = gapless::interp;
  check_method_contract<channelwise<interp::linear<Real>>>(truth);
  check_method_contract<channelwise<interp::pchip<Real>>>(truth);
  check_method_contract<channelwise<interp::akima<Real>>>(truth);
  check_method_contract<channelwise<interp::makima<Real>>>(truth);
  check_method_contract<channelwise<interp::catmull_rom<Real>>>(truth);
  check_method_contract<channelwise<interp::cubic_spline<Real>>>(truth);
  check_method_contract<channelwise<interp::quintic_spline<Real>>>(truth);
}

TEST_CASE_TEMPLATE("fill_gaps: linear fill is exact on a straight line", Real, float, double) {
  clip<Real> c({"A"}, 50, {100.0, 1});
  for (Index r = 0; r < 50; ++r) c.set_position(r, 0, {Real(2 * r), Real(-r), Real(7)});
  auto raw = c;
  cut(raw, 0, 10, 30);
  const auto result = fill_gaps(raw, channelwise<gapless::interp::linear<Real>>{});
  CHECK(result.clip == c);
}

TEST_CASE_TEMPLATE("fill_gaps: gaps longer than max_gap_frames stay NaN and are reported", Real, float, double) {
  auto raw = smooth_clip<Real>();
  cut(raw, 0, 20, 30);  // 10 frames
  cut(raw, 0, 60, 61);  // 1 frame
  cut(raw, 2, 100, 141); // 41 frames
  const auto [filled, report] = fill_gaps(raw, channelwise<gapless::interp::pchip<Real>>{}, {.max_gap_frames = 10});
  CHECK(all_valid(filled, 0, 20, 30));
  CHECK(all_valid(filled, 0, 60, 61));
  CHECK(all_gap(filled, 2, 100, 141));
  REQUIRE(report.gaps.size() == 3);
  CHECK(report.gaps[2].marker == "CLAV");
  CHECK(report.gaps[2].outcome == gap_outcome::too_long);
  CHECK(report.gaps[2].gap.begin == 100);
  CHECK(report.gaps[2].gap.end == 141);
  CHECK(report.method == "pchip");
}

TEST_CASE_TEMPLATE("fill_gaps: edge policies", Real, float, double) {
  const auto truth = smooth_clip<Real>();
  auto raw = truth;
  cut(raw, 0, 0, 4);
  cut(raw, 0, 195, 200);
  using method = channelwise<gapless::interp::cubic_spline<Real>>;

  const auto held = fill_gaps(raw, method{}, {.edges = edge_policy::hold}).clip;
  for (Index r = 0; r < 4; ++r) CHECK(held.position(r, 0) == raw.position(4, 0));
  for (Index r = 195; r < 200; ++r) CHECK(held.position(r, 0) == raw.position(194, 0));

  const auto extrapolated = fill_gaps(raw, method{}, {.edges = edge_policy::extrapolate});
  CHECK(all_valid(extrapolated.clip, 0, 0, 200));
  CHECK(extrapolated.report.left_gaps() == 0);
  // Damped (fill_options::extrapolation_damping_frames = τ): k frames out it lags the end
  // piece by about v·k²/(2τ) — under 1 mm here, where v is about 1 mm per frame.
  for (Index r : {0, 199}) CHECK((extrapolated.clip.position(r, 0) - truth.position(r, 0)).norm() < Real(1.2));
  CHECK(valid_samples_unchanged(raw, extrapolated.clip));

  // max_gap_frames limits edge gaps too.
  const auto limited = fill_gaps(raw, method{}, {.max_gap_frames = 4, .edges = edge_policy::hold});
  CHECK(all_valid(limited.clip, 0, 0, 4));
  CHECK(all_gap(limited.clip, 0, 195, 200));
}

TEST_CASE_TEMPLATE("fill_gaps: markers without enough valid samples are left and reported", Real, float, double) {
  auto raw = smooth_clip<Real>(20);
  cut(raw, 0, 0, 20);  // nothing valid
  cut(raw, 1, 0, 17);  // three valid frames at the end
  cut(raw, 2, 5, 8);
  const auto [filled, report] =
      fill_gaps(raw, channelwise<gapless::interp::linear<Real>>{}, {.edges = edge_policy::hold, .min_valid_samples = 5});
  CHECK(filled.marker(0).array().isNaN().all());
  CHECK(filled.sub_clip(0, 17).select_markers({"LFIN"}).data().array().isNaN().all());
  CHECK(all_valid(filled, 2, 5, 8));
  REQUIRE(report.gaps.size() == 3);
  CHECK(report.gaps[0].outcome == gap_outcome::no_valid_samples);
  CHECK(report.gaps[0].gap.kind == gapless::gap_kind::whole);
  CHECK(report.gaps[1].outcome == gap_outcome::too_few_valid_samples);
  CHECK(report.gaps[2].outcome == gap_outcome::filled);

  // The method's own minimum counts too: a quintic spline needs more than 3 knots.
  auto sparse = smooth_clip<Real>(20);
  cut(sparse, 0, 1, 18);
  const auto q = fill_gaps(sparse, channelwise<gapless::interp::quintic_spline<Real>>{}, {.min_valid_samples = 0});
  CHECK(q.report.gaps[0].outcome == gap_outcome::too_few_valid_samples);
  CHECK(all_gap(q.clip, 0, 1, 18));
}

TEST_CASE_TEMPLATE("fill_gaps: a partly missing marker-frame keeps its valid coordinates", Real, float, double) {
  auto raw = smooth_clip<Real>(30);
  raw.data()(10, 1) = nan_v<Real>; // marker 0, y only
  const Real x_before = raw.data()(10, 0), z_before = raw.data()(10, 2);
  const auto filled = fill_gaps(raw, channelwise<gapless::interp::pchip<Real>>{}).clip;
  CHECK(filled.data()(10, 0) == x_before);
  CHECK(filled.data()(10, 2) == z_before);
  CHECK_FALSE(std::isnan(filled.data()(10, 1)));
  CHECK(valid_samples_unchanged(raw, filled));
}

TEST_CASE_TEMPLATE("fill_gaps: random gaps, every method, valid samples bit-identical", Real, float, double) {
  auto raw = smooth_clip<Real>(400);
  std::mt19937 rng(7);
  for (Index m = 0; m < raw.markers(); ++m)
    for (int k = 0; k < 6; ++k) {
      const Index begin = std::uniform_int_distribution<Index>(0, 380)(rng);
      cut(raw, m, begin, begin + std::uniform_int_distribution<Index>(1, 20)(rng));
    }
  namespace interp = gapless::interp;
  const auto check = [&](const auto& method) {
    const auto result = fill_gaps(raw, method, {.edges = edge_policy::extrapolate});
    CHECK(valid_samples_unchanged(raw, result.clip));
    CHECK(gapless::report_gaps(result.clip).total_missing() == 0);
    CHECK(result.report.left_frames() == 0);
  };
  check(channelwise<interp::linear<Real>>{});
  check(channelwise<interp::pchip<Real>>{});
  check(channelwise<interp::akima<Real>>{});
  check(channelwise<interp::makima<Real>>{});
  check(channelwise<interp::catmull_rom<Real>>{});
  check(channelwise<interp::cubic_spline<Real>>{});
  check(channelwise<interp::cubic_spline<Real>>{{.boundary = interp::natural{}}});
  check(channelwise<interp::quintic_spline<Real>>{});
}

TEST_CASE("fill_options: negative limits are refused") {
  const auto raw = smooth_clip<double>(10);
  CHECK_THROWS_WITH_AS(fill_gaps(raw, channelwise<gapless::interp::linear<double>>{}, {.max_gap_frames = -1}),
                       doctest::Contains("max_gap_frames = -1"), gapless::invalid_argument);
}

namespace {

/// `F` without its support radius: fill_gaps then builds it over every valid row, as MATLAB's
/// interp1 and SciPy do. The reference the windowed fill is checked against.
template <class F>
class whole_range {
public:
  using value_type = typename F::value_type;
  using options = typename F::options;
  static constexpr std::size_t minimum_points = F::minimum_points;
  static constexpr const char* name = F::name;
  whole_range(std::vector<value_type> t, std::vector<value_type> x, options o = {}) : f_(std::move(t), std::move(x), o) {}
  value_type operator()(value_type v) const { return f_(v); }
  value_type prime(value_type v) const { return f_.prime(v); }
  value_type double_prime(value_type v) const { return f_.double_prime(v); }
  void evaluate(std::span<const value_type> p, std::span<value_type> out, gapless::interp::derivative d) const {
    f_.evaluate(p, out, d);
  }
  std::span<const value_type> knots() const { return f_.knots(); }
  std::span<const value_type> values() const { return f_.values(); }

private:
  F f_;
};

template <class F, class Real>
void check_window_matches_whole_range(const clip<Real>& raw, double relative_tolerance) {
  static_assert(gapless::fill::detail::locally_supported<F>);
  static_assert(!gapless::fill::detail::locally_supported<whole_range<F>>);
  const gapless::fill::fill_options o{.edges = edge_policy::extrapolate};
  const auto windowed = fill_gaps(raw, channelwise<F>{}, o).clip;
  const auto reference = fill_gaps(raw, channelwise<whole_range<F>>{}, o).clip;
  INFO("method: ", F::name);
  if (relative_tolerance == 0) {
    CHECK(windowed == reference);
    return;
  }
  const double scale = reference.data().cwiseAbs().maxCoeff();
  CHECK(double((windowed.data() - reference.data()).cwiseAbs().maxCoeff()) <= relative_tolerance * scale);
}

} // namespace

TEST_CASE_TEMPLATE("fill_gaps: per-gap windows give the values of the interpolant over every valid row", Real, float,
                   double) {
  auto raw = smooth_clip<Real>(2000);
  std::mt19937 rng(11);
  std::normal_distribution<double> jitter(0.0, 0.5);
  for (Index i = 0; i < raw.data().size(); ++i) raw.data().data()[i] += static_cast<Real>(jitter(rng));
  for (Index m = 0; m < raw.markers(); ++m)
    for (int k = 0; k < 40; ++k) { // gaps of 1-40 frames, some touching each other's windows
      const Index begin = std::uniform_int_distribution<Index>(0, 1960)(rng);
      cut(raw, m, begin, begin + std::uniform_int_distribution<Index>(1, 40)(rng));
    }
  namespace interp = gapless::interp;
  // Local methods: the same arithmetic on the same knots, so the same bits.
  check_window_matches_whole_range<interp::linear<Real>>(raw, 0);
  check_window_matches_whole_range<interp::pchip<Real>>(raw, 0);
  check_window_matches_whole_range<interp::akima<Real>>(raw, 0);
  check_window_matches_whole_range<interp::makima<Real>>(raw, 0);
  check_window_matches_whole_range<interp::catmull_rom<Real>>(raw, 0);
  // Global splines: beyond the radius a knot's influence is below rounding; what is left is
  // the rounding of two different solves.
  const double rounding = std::is_same_v<Real, float> ? 1e-5 : 1e-13;
  check_window_matches_whole_range<interp::cubic_spline<Real>>(raw, rounding);
  check_window_matches_whole_range<interp::quintic_spline<Real>>(raw, rounding);
}
