// SPDX-License-Identifier: MIT
// What the points are: marker names split and normalised, the body part a label names, the
// built-in stick figure's links, and the vertical axis from where the head is. (Hands and
// trunk are tested with the takes they are chosen in, in splice_test.cpp; label repair in
// relabel_test.cpp.)
#include <doctest/doctest.h>

#include <gapless/markers/links.hpp>
#include <gapless/markers/names.hpp>
#include <gapless/markers/vertical.hpp>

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
