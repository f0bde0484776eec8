// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// The synthetic signer's vocabulary: the thesis's signs (mother, cat, table; black, wooden,
/// pretty, stranger's), each a hand path with handshapes, and the joint angles that reach it.
///
/// A sign is written the way a signer would describe it — where the back of each hand is and
/// what shape the hand has at each moment — and turned into joint angles by inverse
/// kinematics, so every path is reachable and the arm moves as an arm does.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "synth/signer.hpp"

namespace gapless::synth {

/// One hand at one moment of a sign: where its HAND marker (the back of the hand) is, in the
/// model frame (mm), and the handshape.
struct hand_key {
  Eigen::Vector3d at = Eigen::Vector3d::Zero();
  double pronation = 0, wrist_flexion = 0, wrist_deviation = 0;
  std::array<double, 5> curl{};
};

/// One moment of a sign; a hand without a key rests by the thigh.
struct sign_key {
  double seconds = 0; ///< from the first key of the sign
  std::optional<hand_key> right, left;
  double head_nod = 0, head_turn = 0, jaw_open = 0;
};

/// A sign: its name, whether it is a noun, and its keys from the first (where the sign
/// starts: the hands have arrived) to the last (where it ends, before the hands leave).
struct sign_definition {
  std::string name;
  bool noun = false;
  std::vector<sign_key> keys;
  double seconds() const { return keys.back().seconds; }
};

/// The seven signs, nouns first: mother, cat, table, black, wooden, pretty, stranger's.
const std::vector<sign_definition>& vocabulary();

/// The sign called `name`; throws std::invalid_argument naming the known signs otherwise.
const sign_definition& sign_named(std::string_view name);

/// The noun + adjective pairs that make sense (the thesis records pairs as noun + adjective):
/// mother pretty, mother stranger's, cat black, cat pretty, table wooden, table black.
const std::vector<std::pair<std::string, std::string>>& natural_pairs();

/// The joint angles of `key`: each keyed hand placed by inverse kinematics (shoulder and
/// elbow; the forearm and wrist angles and the curls are the key's), starting from `from` so
/// that consecutive keys give neighbouring solutions. Unkeyed hands rest.
pose solve(const sign_key& key, const pose& from = pose{});

/// How far the HAND marker of the solved pose is from where `key` asks (mm, the larger of
/// the two hands): 0 for a reachable key.
double reach_error(const sign_key& key, const pose& solved);

} // namespace gapless::synth
