// SPDX-License-Identifier: MIT
// The checks every subcommand makes before any work (see checks.hpp).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <mutex>
#include <ostream>
#include <set>
#include <sstream>
#include <system_error>

#include <unistd.h>

#include <gapless/filter.hpp>
#include <gapless/markers/names.hpp>

#include "checks.hpp"

namespace gapless::cli {

namespace fs = std::filesystem;

namespace {

bool writable(const fs::path& p) { return ::access(p.c_str(), W_OK | X_OK) == 0; }

} // namespace

// --- files ------------------------------------------------------------------------------

void check_files(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs) {
  std::error_code ec;
  for (const auto& argument : inputs) {
    if (argument.empty()) continue;
    const std::string in = file_of(argument); // FILE@FIRST:LAST reads FILE
    const auto status = fs::status(in, ec);
    if (!fs::exists(status)) throw usage_error("cannot read \"" + in + "\": no such file");
    if (fs::is_directory(status)) throw usage_error("cannot read \"" + in + "\": it is a folder, not a file");
    if (!fs::is_regular_file(status)) throw usage_error("cannot read \"" + in + "\": not a regular file");
    if (::access(in.c_str(), R_OK) != 0) throw usage_error("cannot read \"" + in + "\": permission denied");
  }
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const auto& out = outputs[i];
    if (out.empty()) continue;
    const fs::path path(out);
    if (fs::is_directory(path, ec))
      throw usage_error("cannot write \"" + out + "\": it is a folder; give a file name");
    if (!path.has_filename()) throw usage_error("cannot write \"" + out + "\": it names a folder; give a file name");
    const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    if (!fs::exists(folder, ec))
      throw usage_error("cannot write \"" + out + "\": the folder \"" + folder.string() + "\" does not exist");
    if (!fs::is_directory(folder, ec))
      throw usage_error("cannot write \"" + out + "\": \"" + folder.string() + "\" is not a folder");
    if (!writable(folder))
      throw usage_error("cannot write \"" + out + "\": no permission to write in the folder \"" + folder.string() + "\"");
    if (fs::exists(path, ec) && ::access(path.c_str(), W_OK) != 0)
      throw usage_error("cannot write \"" + out + "\": the file exists and is read-only");
    for (const auto& in : inputs)
      if (!in.empty()) refuse_to_overwrite(in, out);
    for (std::size_t j = 0; j < i; ++j)
      if (outputs[j] == out || (fs::exists(path, ec) && fs::equivalent(outputs[j], out, ec)))
        throw usage_error("\"" + out + "\" is given as two outputs; give each output its own file");
  }
}

void check_output_folder(const std::string& dir) {
  std::error_code ec;
  const fs::path path(dir);
  if (fs::exists(path, ec)) {
    if (!fs::is_directory(path, ec)) throw usage_error("cannot write into \"" + dir + "\": it is a file, not a folder");
    if (!writable(path)) throw usage_error("cannot write into \"" + dir + "\": no permission to write in it");
    return;
  }
  // The folder is created: its nearest existing ancestor must be a writable folder.
  fs::path ancestor = fs::absolute(path, ec).parent_path();
  while (!ancestor.empty() && !fs::exists(ancestor, ec) && ancestor != ancestor.parent_path()) ancestor = ancestor.parent_path();
  if (!fs::is_directory(ancestor, ec))
    throw usage_error("cannot create the folder \"" + dir + "\": \"" + ancestor.string() + "\" is not a folder");
  if (!writable(ancestor))
    throw usage_error("cannot create the folder \"" + dir + "\": no permission to write in \"" + ancestor.string() + "\"");
}

// --- numbers ----------------------------------------------------------------------------

std::string number_text(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

double lowest_usable_cutoff(int order, double rate_hz) {
  const auto usable = [&](double fc) {
    const auto f = filter::butterworth_lowpass<double>(order, fc, rate_hz);
    double gain = 1.0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const auto& s = f[i];
      const double a_sum = 1.0 + double(s.a1) + double(s.a2);
      if (a_sum == 0.0) return false;
      gain *= (double(s.b0) + double(s.b1) + double(s.b2)) / a_sum;
    }
    return std::abs(gain - 1.0) < 1e-6;
  };
  // Bisection on the logarithm of the cutoff between an unusable and a usable one.
  double lo = std::log(rate_hz * 1e-15), hi = std::log(rate_hz * 0.01);
  if (usable(std::exp(lo))) return std::exp(lo);
  for (int i = 0; i < 60; ++i) {
    const double mid = (lo + hi) / 2;
    (usable(std::exp(mid)) ? hi : lo) = mid;
  }
  return std::exp(hi);
}

void check_lowpass_cutoff(const std::string& what, int order, double cutoff_hz, double rate_hz) {
  const double nyquist = rate_hz / 2;
  if (!std::isfinite(cutoff_hz) || !(cutoff_hz > 0) || !(cutoff_hz < nyquist))
    throw usage_error(what + " must be above 0 Hz and below Nyquist (" + number_text(nyquist) + " Hz for this file), got " +
                      number_text(cutoff_hz));
  const double lowest = lowest_usable_cutoff(order, rate_hz);
  if (cutoff_hz < lowest) {
    std::ostringstream s;
    s << what << " " << number_text(cutoff_hz) << " Hz is too low: an order-" << order << " Butterworth filter at "
      << number_text(rate_hz) << " Hz loses its precision below " << std::setprecision(2) << lowest
      << " Hz (the lowest usable cutoff)";
    throw usage_error(s.str());
  }
}

// --- marker names -----------------------------------------------------------------------

namespace {

using markers::detail::upper;

std::string base_of(const std::string& name) {
  const auto colon = name.rfind(':');
  return colon == std::string::npos ? name : name.substr(colon + 1);
}

bool has_subject(const std::string& name) { return name.find(':') != std::string::npos; }

/// Levenshtein distance of the first 64 characters of each (bounded work on any input).
std::size_t distance(std::string_view a, std::string_view b) {
  a = a.substr(0, 64);
  b = b.substr(0, 64);
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

} // namespace

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + names[i];
  return out;
}

std::vector<std::string> nearest_names(const std::vector<std::string>& names, const std::string& name, std::size_t count) {
  const std::string key = upper(name), key_base = upper(base_of(name));
  std::vector<std::pair<std::size_t, std::size_t>> scored; // distance, index
  for (std::size_t i = 0; i < names.size(); ++i)
    scored.emplace_back(std::min(distance(key, upper(names[i])), distance(key_base, upper(base_of(names[i])))), i);
  std::stable_sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> out;
  for (std::size_t i = 0; i < scored.size() && i < count; ++i) out.push_back(names[scored[i].second]);
  return out;
}

index_type resolve_marker(const clip<double>& c, const std::string& name, const std::string& option,
                          const std::string& file) {
  if (auto m = c.find_marker(name)) return *m;
  const auto& names = c.marker_names();
  const auto matches = [&](auto&& same) {
    std::vector<index_type> out;
    for (std::size_t i = 0; i < names.size(); ++i)
      if (same(names[i])) out.push_back(static_cast<index_type>(i));
    return out;
  };
  const std::string key = upper(name), key_base = upper(base_of(name));
  auto found = matches([&](const std::string& n) { return upper(n) == key; });
  if (found.empty())
    found = matches([&](const std::string& n) {
      return (!has_subject(name) || !has_subject(n)) && upper(base_of(n)) == key_base;
    });
  if (found.size() == 1) return found[0];
  const std::string where = option + ": ";
  if (found.size() > 1) {
    std::vector<std::string> candidates;
    for (index_type m : found) candidates.push_back(names[std::size_t(m)]);
    throw usage_error(where + name + " is ambiguous in " + file + ": it could be " + joined(candidates) +
                      "; give the full name");
  }
  if (names.empty()) throw usage_error(where + "no marker " + name + " in " + file + ": it has no markers");
  throw usage_error(where + "no marker " + name + " in " + file + "; nearest: " + joined(nearest_names(names, name)));
}

std::vector<std::string> resolve_markers(const clip<double>& c, const std::vector<std::string>& names,
                                         const std::string& option, const std::string& file) {
  std::vector<std::string> out;
  std::vector<index_type> seen;
  for (const auto& name : names) {
    const index_type m = resolve_marker(c, name, option, file);
    if (const auto it = std::find(seen.begin(), seen.end(), m); it != seen.end()) {
      const std::string& earlier = names[std::size_t(it - seen.begin())];
      throw usage_error(option + ": " + (earlier == name ? "names " + name + " twice"
                                                         : earlier + " and " + name + " are the same marker (" +
                                                               c.marker_name(m) + ")") +
                        "; name each marker once");
    }
    seen.push_back(m);
    out.push_back(c.marker_name(m));
  }
  return out;
}

void note_renamed_labels(const c3d::recording& rec, const std::string& file, std::ostream& os) {
  // Once per file and run; the folder form of clean, fill and filter reads files on several
  // threads (batch.cpp), hence the lock.
  static std::mutex noted_mutex;
  static std::set<std::string> noted;
  const auto& names = rec.points.marker_names();
  std::vector<std::string> renamed;
  std::size_t repeated = 0, empty = 0;
  for (std::size_t i = 0; i < names.size() && i < rec.labels.size(); ++i) {
    if (names[i] == rec.labels[i]) continue;
    (rec.labels[i].empty() ? empty : repeated) += 1;
    renamed.push_back(names[i] + " (" + (rec.labels[i].empty() ? std::string("no label") : rec.labels[i]) + ")");
  }
  if (renamed.empty()) return;
  {
    const std::lock_guard lock(noted_mutex);
    if (!noted.insert(file).second) return;
  }
  std::string what;
  if (repeated) what = std::to_string(repeated) + (repeated == 1 ? " repeated label" : " repeated labels");
  if (empty) what += (what.empty() ? "" : " and ") + std::to_string(empty) + (empty == 1 ? " empty label" : " empty labels");
  const std::size_t shown_count = std::min<std::size_t>(renamed.size(), 6);
  std::string list = joined(std::vector<std::string>(renamed.begin(), renamed.begin() + static_cast<std::ptrdiff_t>(shown_count)));
  if (renamed.size() > shown_count) list += ", ... (" + std::to_string(renamed.size()) + " in all)";
  os << file << ": " << what << " shown renamed: " << list << '\n';
}

index_type valid_frames(const clip<double>& c, index_type m) {
  index_type n = 0;
  for (index_type r = 0; r < c.frames(); ++r) n += c.is_gap(r, m) ? 0 : 1;
  return n;
}

} // namespace gapless::cli
