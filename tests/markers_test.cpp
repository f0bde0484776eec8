// SPDX-License-Identifier: MIT
// What the points are: marker names split and normalised, the body part a label names, the
// built-in stick figure's links, and the vertical axis from where the head is. (Hands and
// trunk are tested with the takes they are chosen in, in splice_test.cpp; label repair in
// relabel_test.cpp.)
#include <doctest/doctest.h>

#include <gapless/markers/links.hpp>
#include <gapless/markers/names.hpp>
#include <gapless/markers/vertical.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <vector>

using gapless::axis;
using gapless::clip;
using gapless::index_type;
namespace markers = gapless::markers;

TEST_CASE("marker names: subject and upper-cased base, and the body part a label names") {
  const auto parts = markers::label_parts("Anna:lwra");
  CHECK(parts.subject == "Anna");
  CHECK(parts.base == "LWRA");
  CHECK(markers::label_parts("RFIN").subject.empty());
  CHECK(markers::marker_label("a:b:RHand") == "RHAND");
  CHECK(markers::non_hand_part("RFHD") == "head");
  CHECK(markers::non_hand_part("LTH2") == "leg");
  CHECK(markers::non_hand_part("LKNE") == "leg");
  CHECK(markers::non_hand_part("C7") == "trunk");
  CHECK(markers::non_hand_part("RELB") == "elbow or upper arm");
  CHECK(markers::non_hand_part("RWRA").empty());
  CHECK(markers::non_hand_part("M6").empty());
  const auto subjects = markers::by_subject({"A:LSHO", "B:LSHO", "RSHO"});
  CHECK(subjects.size() == 3);
  CHECK(subjects.at("B").at("LSHO") == 1);
  CHECK(subjects.at("").at("RSHO") == 2);
}

TEST_CASE("stick_figure_links: the rules by side, alternatives in order, within one subject") {
  using pair = markers::marker_pair;
  // LSHO-LELB, LELB-LWRA, LELB-LWRB, LWRA-LWRB; RSHO has no elbow: no line; C7-LSHO, C7-RSHO.
  const std::vector<std::string> names{"LSHO", "LELB", "LWRA", "LWRB", "RSHO", "C7"};
  CHECK(markers::stick_figure_links(names) ==
        std::set<pair>{{0, 1}, {1, 2}, {1, 3}, {2, 3}, {0, 5}, {4, 5}});
  // A rule's first alternative present wins: *SHO before *FSH, so LFSH hangs from nothing.
  CHECK(markers::stick_figure_links({"LFSH", "LSHO", "LELB"}) == std::set<pair>{{1, 2}});
  CHECK(markers::stick_figure_links({"LFSH", "LELB"}) == std::set<pair>{{0, 1}});
  // Two subjects are never linked to each other.
  CHECK(markers::stick_figure_links({"A:LFHD", "B:RFHD"}).empty());
  CHECK(markers::stick_figure_links({"A:LFHD", "A:RFHD", "b:lfhd", "b:rfhd"}) == std::set<pair>{{0, 1}, {2, 3}});
  CHECK(markers::stick_figure_links({"M1", "M2"}).empty());
}

TEST_CASE_TEMPLATE("detect_vertical: the axis the head is above the trunk along, else the hint, else z", Real, float,
                   double) {
  // A body standing along y: head markers at y = 1700, trunk and feet lower; x and z spread.
  clip<Real> body({"LFHD", "RFHD", "C7", "STRN", "LASI", "RASI", "LANK", "RANK"}, 50, {100.0, 1});
  const double height[] = {1700, 1700, 1500, 1300, 1000, 1000, 100, 100};
  for (index_type r = 0; r < body.frames(); ++r)
    for (index_type m = 0; m < body.markers(); ++m)
      body.set_position(r, m,
                        typename clip<Real>::point(Real(m % 2 ? 150 : -150), Real(height[m]), Real(40 * (m % 3))));
  const auto up = markers::detect_vertical(body);
  CHECK(up.vertical == axis::y);
  CHECK(up.reason == "head above trunk");
  // Upside down (−y up): no axis has the head above the trunk, so the hint decides.
  clip<Real> flipped = body;
  flipped.data() = -body.data();
  const markers::vertical_choice hint{axis::x, "POINT:Y_SCREEN +X"};
  CHECK(markers::detect_vertical(flipped, hint).vertical == axis::x);
  CHECK(markers::detect_vertical(flipped, hint).reason == "POINT:Y_SCREEN +X");
  CHECK(markers::detect_vertical(flipped).vertical == axis::z);
  CHECK(markers::detect_vertical(flipped).reason == "default");
  // Names that say nothing about the body: the hint, else z.
  clip<Real> anonymous({"M1", "M2"}, 10, {100.0, 1});
  CHECK(markers::detect_vertical(anonymous).vertical == axis::z);
  // Model outputs are not where the body is: an "LFHD" that is an angle does not count.
  clip<Real> outputs = body;
  outputs.set_role(0, gapless::point_role::angle);
  outputs.set_role(1, gapless::point_role::angle);
  outputs.set_role(2, gapless::point_role::angle);
  CHECK(markers::detect_vertical(outputs).reason == "default");
}

namespace {

using pair = markers::marker_pair;

/// The links of `names` as "A-B" strings (the two names in alphabetical order), for readable checks.
std::set<std::string> named_links(const std::vector<std::string>& names) {
  std::set<std::string> out;
  for (const auto& [a, b] : markers::stick_figure_links(names)) {
    const auto [x, y] = std::minmax(names[static_cast<std::size_t>(a)], names[static_cast<std::size_t>(b)]);
    out.insert(x + "-" + y);
  }
  return out;
}

/// True when every name is an end of some link.
bool all_linked(const std::vector<std::string>& names) {
  std::set<index_type> ends;
  for (const auto& [a, b] : markers::stick_figure_links(names)) ends.insert(a), ends.insert(b);
  return ends.size() == names.size();
}

} // namespace

TEST_CASE("stick_figure_links: the trunk is joined to the pelvis, front and back") {
  // Plug-in-Gait without SACR: T10 to both PSIS, STRN to both ASIS.
  const auto pig = named_links({"C7", "T10", "CLAV", "STRN", "LASI", "RASI", "LPSI", "RPSI"});
  for (const char* link : {"LPSI-T10", "RPSI-T10", "LASI-STRN", "RASI-STRN", "LASI-RASI", "LPSI-RPSI", "LASI-LPSI"})
    CHECK_MESSAGE(pig.contains(link), std::string(link));
  // With SACR the back goes to it, not to the PSIS.
  const auto sacrum = named_links({"T10", "SACR", "LPSI", "RPSI"});
  CHECK(sacrum.contains("SACR-T10"));
  CHECK_FALSE(sacrum.contains("LPSI-T10"));
  // Vicon's waist markers: the front and back waist.
  const auto waist = named_links({"C7", "T10", "STRN", "LFWT", "RFWT", "LBWT", "RBWT"});
  CHECK(waist.contains("LFWT-STRN"));
  CHECK(waist.contains("RBWT-T10"));
}

TEST_CASE("stick_figure_links: every marker of the shared Plug-in-Gait, Qualisys and ART takes is linked") {
  // test1.c3d: Plug-in-Gait full body with forearm, upper arm and fifth metatarsal markers.
  CHECK(all_linked({"C7",   "CLAV", "LANK", "LASI", "LBHD", "LELB", "LFHD", "LFIN", "LFRA", "LHEE",
                    "LKNE", "LMT5", "LPSI", "LSHO", "LTHI", "LTIB", "LTOE", "LUPA", "LWRA", "LWRB",
                    "RANK", "RASI", "RBHD", "RELB", "RFHD", "RFIN", "RFRA", "RHEE", "RKNE", "RMT5",
                    "RPSI", "RSHO", "RTHI", "RTIB", "RTOE", "RUPA", "RWRA", "RWRB", "STRN", "T10"}));
  // Qualisys.c3d without its wands (which rigid_links joins).
  const std::vector<std::string> qualisys{
      "L_IAS", "L_IPS", "R_IPS", "R_IAS", "SNJ",   "SXS",   "TV8",   "CV7",   "R_SCAP", "L_HDF", "L_HDB",
      "R_HDB", "R_HDF", "L_FTC", "L_FLE", "L_FME", "L_FAX", "L_TTC", "L_FAL", "L_TAM",  "L_FCC", "L_FM1",
      "L_FM5", "R_FTC", "R_FLE", "R_FME", "R_FAX", "R_TTC", "R_FAL", "R_TAM", "R_FCC",  "R_FM1", "R_FM5",
      "L_HM5", "L_HM2", "L_UHE", "L_RSP", "L_HLE", "L_HME", "R_HM5", "R_HM2", "R_UHE",  "R_RSP", "R_HLE",
      "R_HME", "L_SAJ", "R_SAJ"};
  CHECK(all_linked(qualisys));
  const auto q = named_links(qualisys);
  for (const char* link : {"L_IAS-R_IAS", "L_IAS-SXS", "R_IPS-TV8", "L_FLE-L_FTC", "L_FAL-L_FCC", "L_HLE-L_RSP", "R_HLE-R_SAJ"})
    CHECK_MESSAGE(q.contains(link), std::string(link));
  // ART's body (Human4:..., without the fingers).
  CHECK(all_linked({"H:PELV", "H:LLSP", "H:ULSP", "H:LTSP", "H:UTSP", "H:NECK", "H:HEAD", "H:LSHO", "H:LUAR", "H:LLAR",
                    "H:LHAN", "H:RSHO", "H:RUAR", "H:RLAR", "H:RHAN", "H:LULE", "H:LLLE", "H:LFOO", "H:RULE", "H:RLLE",
                    "H:RFOO"}));
}

TEST_CASE("virtual_axis_points: a stem with all of O, A, L and P, per subject") {
  const std::vector<std::string> names{"PELO", "PELA", "PELL", "PELP", "LFEO", "LFEA", "LFEL", "RTOE",
                                       "LASI", "CentreOfMass", "S:HEDO", "S:HEDA", "S:HEDL", "S:HEDP", "T:HEDO"};
  // LFE lacks P; T:HEDO's subject has no HEDA; RTOE, LASI are markers.
  CHECK(markers::virtual_axis_points(names) == std::vector<index_type>{0, 1, 2, 3, 10, 11, 12, 13});
  CHECK(markers::virtual_axis_points({"LASI", "RASI"}).empty());
}

TEST_CASE_TEMPLATE("rigid_links: markers whose distances hold over the take, nearest neighbours only", Real, float, double) {
  // A rigid triangle (0, 1, 2) turning and walking along x; a marker (3) swinging about
  // marker 0 on a lengthening arm; a far rigid pair (4, 5) beside an anchor (6) that is
  // rigid with 4 but too far to be among its neighbours when neighbours = 1.
  clip<Real> c({"A", "B", "C", "FREE", "P", "Q", "ANCHOR"}, 300, {100.0, 1});
  for (index_type r = 0; r < c.frames(); ++r) {
    const double t = double(r) / 100.0, turn = 0.8 * std::sin(t), cx = 400.0 * t;
    const auto at = [&](double x, double y, double z) {
      return typename clip<Real>::point(Real(cx + x * std::cos(turn) - y * std::sin(turn)), Real(x * std::sin(turn) + y * std::cos(turn)),
                                        Real(z));
    };
    c.set_position(r, 0, at(0, 0, 1000));
    c.set_position(r, 1, at(120, 0, 1000));
    c.set_position(r, 2, at(0, 90, 1000));
    const double arm = 150 + 100 * std::sin(3 * t);
    c.set_position(r, 3, at(arm * std::cos(2 * t), arm * std::sin(2 * t), 1000 + 50 * std::cos(5 * t)));
    c.set_position(r, 4, at(3000, 0, 0));
    c.set_position(r, 5, at(3060, 0, 0));
    c.set_position(r, 6, at(3000, 0, 500));
  }
  const auto triangle = markers::rigid_links(c, {0, 1, 2, 3});
  CHECK(triangle == std::set<pair>{{0, 1}, {0, 2}, {1, 2}});
  // Anchors are joined to loose markers, never to each other.
  CHECK(markers::rigid_links(c, {4}, {5, 6}) == std::set<pair>{{4, 5}, {4, 6}});
  CHECK(markers::rigid_links(c, {4}, {5, 6}, {.neighbours = 1}) == std::set<pair>{{4, 5}});
  // A marker seen on few frames is never joined.
  clip<Real> seldom = c;
  for (index_type r = 0; r < seldom.frames(); ++r)
    if (r % 10 != 0) seldom.set_gap(r, 5);
  CHECK(markers::rigid_links(seldom, {4}, {5, 6}) == std::set<pair>{{4, 6}});
  // A marker that moves on its own has no rigid neighbour.
  CHECK(markers::rigid_links(c, {3}, {0, 1, 2}).empty());
}
