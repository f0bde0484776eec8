// SPDX-License-Identifier: MIT
// The folder form of clean, fill and filter (batch.hpp, docs/howto/batch.md): every *.c3d of
// a folder, on worker threads, each file's log in its own file, the progress on stderr and
// a summary on stdout.
#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <new>
#include <sstream>
#include <thread>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "batch.hpp"
#include "checks.hpp"
#include "json_text.hpp"

namespace gapless::cli {

namespace fs = std::filesystem;

namespace {

using steady = std::chrono::steady_clock;

/// One file of the batch and, once done, how it went.
struct take_result {
  std::string name; ///< the file's name in the input folder
  bool ok = false;
  double seconds = 0;
  std::string error; ///< the message, when it failed
  take_numbers numbers;
};

/// One line: newlines and tabs of a message become spaces (as main prints errors).
std::string one_line(std::string s) {
  for (char& ch : s)
    if (ch == '\n' || ch == '\r' || ch == '\t') ch = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

/// The message of the exception being handled, in the words main would print it.
std::string error_text() {
  try {
    throw;
  } catch (const fs::filesystem_error& e) {
    std::string what = "cannot access \"" + e.path1().string() + "\"";
    if (!e.path2().empty()) what += " or \"" + e.path2().string() + "\"";
    return what + ": " + e.code().message();
  } catch (const nlohmann::json::exception& e) {
    std::string what = e.what();
    if (const auto close = what.find("] "); what.starts_with("[json.exception.") && close != std::string::npos)
      what = what.substr(close + 2);
    return "unexpected JSON content: " + what;
  } catch (const std::bad_alloc&) {
    return "out of memory: the input asks for more memory than this machine has";
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unexpected failure (not a standard exception); please report how to reproduce it";
  }
}

std::string lower(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

/// The log of take `name` in the output folder: NAME.log (walk.c3d: walk.log).
std::string log_name(const std::string& name) { return fs::path(name).stem().string() + ".log"; }

/// The names of the *.c3d files (any case of the extension) in `dir`, not its subfolders,
/// sorted.
std::vector<std::string> takes_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::error_code ec;
    if (entry.is_regular_file(ec) && lower(entry.path().extension().string()) == ".c3d")
      names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

/// "a, b, c and 4 more": the first `count` of `names`.
std::string first_names(const std::vector<std::string>& names, std::size_t count = 3) {
  if (names.size() <= count) return joined(names);
  return joined(std::vector<std::string>(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(count))) + " and " +
         std::to_string(names.size() - count) + " more";
}

/// Seconds as a clock: "0:42", "12:05", "1:02:03".
std::string clock_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  std::ostringstream out;
  if (s >= 3600) out << s / 3600 << ':' << std::setw(2) << std::setfill('0') << (s / 60) % 60;
  else out << s / 60;
  out << ':' << std::setw(2) << std::setfill('0') << s % 60;
  return out.str();
}

std::string fixed(double v, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << v;
  return out.str();
}

/// "[=====>    ] 12/40 files, 1 failed, ETA 0:42".
std::string progress_bar(std::size_t done, std::size_t total, std::size_t failed, double elapsed) {
  constexpr std::size_t width = 30;
  const std::size_t filled = total ? width * done / total : width;
  std::string bar(filled, '=');
  if (filled < width) bar += '>';
  bar.resize(width, ' ');
  const std::string eta =
      done == 0 ? "-:--" : clock_text(elapsed / static_cast<double>(done) * static_cast<double>(total - done));
  return "[" + bar + "] " + std::to_string(done) + "/" + std::to_string(total) + " files, " + std::to_string(failed) +
         " failed, ETA " + eta;
}

/// Runs `work` on one take, its log in `out_dir`; never throws (a failure is the result's).
void run_one(const take_work& work, const fs::path& in_dir, const fs::path& out_dir, take_result& r) {
  const auto start = steady::now();
  const fs::path log_path = out_dir / log_name(r.name);
  std::ofstream log(log_path);
  try {
    if (!log) throw usage_error("cannot write the log \"" + log_path.string() + "\"");
    r.numbers = work((in_dir / r.name).string(), (out_dir / r.name).string(), log);
    r.ok = true;
  } catch (...) {
    r.error = one_line(error_text());
  }
  if (!r.ok && log) log << "gapless: error: " << r.error << '\n';
  log.close();
  if (r.ok && !log) {
    r.ok = false;
    r.error = "cannot write the log \"" + log_path.string() + "\"";
  }
  r.seconds = std::chrono::duration<double>(steady::now() - start).count();
}

/// The summary table, the failures with their errors, and the totals.
void print_summary(std::ostream& os, const std::vector<take_result>& results, double wall, unsigned jobs) {
  const bool spikes = std::any_of(results.begin(), results.end(), [](const take_result& r) { return r.numbers.spikes.has_value(); });
  std::size_t width = 4;
  for (const auto& r : results) width = std::max(width, r.name.size());
  const auto w = static_cast<int>(width);
  os << std::left << std::setw(w) << "file" << std::right << std::setw(8) << "status" << std::setw(9) << "seconds"
     << std::setw(13) << "gaps before" << std::setw(7) << "after" << std::setw(16) << "missing before" << std::setw(9)
     << "after" << (spikes ? "   spikes" : "") << '\n';
  index_type gaps_before = 0, gaps_after = 0, missing_before = 0, missing_after = 0, spikes_total = 0;
  double work = 0;
  std::size_t failed = 0;
  for (const auto& r : results) {
    work += r.seconds;
    os << std::left << std::setw(w) << r.name << std::right << std::setw(8) << (r.ok ? "ok" : "failed") << std::setw(9)
       << fixed(r.seconds, 2);
    if (!r.ok) {
      ++failed;
      os << std::setw(13) << "-" << std::setw(7) << "-" << std::setw(16) << "-" << std::setw(9) << "-"
         << (spikes ? "        -" : "") << '\n';
      continue;
    }
    const auto& n = r.numbers;
    os << std::setw(13) << n.gaps_before << std::setw(7) << n.gaps_after << std::setw(16) << n.missing_before << std::setw(9)
       << n.missing_after;
    if (spikes) os << std::setw(9) << (n.spikes ? std::to_string(*n.spikes) : std::string("-"));
    os << '\n';
    gaps_before += n.gaps_before;
    gaps_after += n.gaps_after;
    missing_before += n.missing_before;
    missing_after += n.missing_after;
    spikes_total += n.spikes.value_or(0);
  }
  if (failed) {
    os << "failed:\n";
    for (const auto& r : results)
      if (!r.ok) os << "  " << r.name << ": " << r.error << '\n';
  }
  os << "total: " << results.size() << " files, " << results.size() - failed << " ok, " << failed << " failed; over the ok "
     << "files gaps " << gaps_before << " → " << gaps_after << ", missing marker-frames " << missing_before << " → "
     << missing_after;
  if (spikes) os << ", spikes replaced " << spikes_total;
  os << "; " << fixed(work, 1) << " s of work in " << fixed(wall, 1) << " s with " << jobs << (jobs == 1 ? " job" : " jobs")
     << '\n';
}

/// The summary as JSON (docs/howto/batch.md has the schema).
std::string report_json(const batch_request& r, const std::vector<take_result>& results, double wall, unsigned jobs) {
  nlohmann::json files = nlohmann::json::array();
  for (const auto& t : results) {
    nlohmann::json f = {{"file", t.name}, {"status", t.ok ? "ok" : "failed"}, {"seconds", t.seconds}, {"log", log_name(t.name)}};
    f["error"] = t.ok ? nlohmann::json(nullptr) : nlohmann::json(t.error);
    const auto number = [&](index_type v) { return t.ok ? nlohmann::json(v) : nlohmann::json(nullptr); };
    f["gaps_before"] = number(t.numbers.gaps_before);
    f["gaps_after"] = number(t.numbers.gaps_after);
    f["missing_before"] = number(t.numbers.missing_before);
    f["missing_after"] = number(t.numbers.missing_after);
    if (r.command == "filter") f["spikes"] = t.ok && t.numbers.spikes ? nlohmann::json(*t.numbers.spikes) : nlohmann::json(nullptr);
    files.push_back(std::move(f));
  }
  const auto failed = static_cast<std::size_t>(std::count_if(results.begin(), results.end(), [](const take_result& t) { return !t.ok; }));
  const nlohmann::json j = {{"command", r.command}, {"input", file_of(r.in)}, {"output", r.output},
                            {"jobs", jobs},         {"wall_seconds", wall},   {"ok", results.size() - failed},
                            {"failed", failed},     {"files", std::move(files)}};
  return json_text(j, 2, true) + "\n";
}

} // namespace

bool is_batch(const batch_request& r) {
  std::error_code ec;
  std::string file = r.in;
  try {
    file = file_of(r.in);
  } catch (const usage_error&) {
    // A malformed range: the single-file command says so in its own order.
  }
  if (!file.empty() && fs::is_directory(file, ec)) {
    if (r.json)
      throw usage_error("--json prints one take's report; for the folder \"" + file +
                        "\" give --report FILE.json (the batch's summary) and find each take's log in OUTDIR");
    return true;
  }
  std::vector<std::string> given;
  if (!r.output.empty()) given.emplace_back("-o/--output");
  if (r.jobs) given.emplace_back("--jobs");
  if (r.overwrite) given.emplace_back("--overwrite");
  if (given.empty()) return false;
  if (!file.empty() && !fs::exists(file, ec)) throw usage_error("cannot read \"" + file + "\": no such file or folder");
  throw usage_error(joined(given) + (given.size() == 1 ? " is" : " are") +
                    " for a folder IN (every *.c3d in it, gapless " + r.command +
                    " DIR -o OUTDIR); with one file give OUT: gapless " + r.command + " IN.c3d OUT.c3d");
}

c3d::recording load_into_log(const std::string& file, std::ostream& log) {
  check_files({file}, {});
  auto rec = c3d::read(file);
  note_renamed_labels(rec, file, log);
  return rec;
}

void run_batch(const batch_request& r, const take_work& work) {
  // Everything that can be refused is refused here, before any file is read.
  const take_path take = parse_take_path(r.in);
  const fs::path dir = take.file;
  if (take.ranged())
    throw usage_error("\"" + r.in + "\": a frame range (@FIRST:LAST) takes one file, and \"" + take.file +
                      "\" is a folder; trim the takes first (gapless trim), or run on each file");
  if (!r.out.empty())
    throw usage_error("cannot read \"" + take.file + "\" as one take: it is a folder, not a file; to " + r.command +
                      " every *.c3d in it give -o OUTDIR instead of OUT (\"" + r.out + "\")");
  if (r.output.empty())
    throw usage_error("\"" + take.file + "\" is a folder: give -o OUTDIR, the folder its outputs and logs go into (gapless " +
                      r.command + " DIR -o OUTDIR)");
  if (::access(dir.c_str(), R_OK | X_OK) != 0) throw usage_error("cannot read the folder \"" + take.file + "\": permission denied");
  check_output_folder(r.output);
  const fs::path out_dir = r.output;
  std::error_code ec;
  if (fs::exists(out_dir, ec) && fs::equivalent(dir, out_dir, ec))
    throw usage_error("-o \"" + r.output + "\" is the input folder: the outputs would overwrite the takes; give another folder");
  const auto names = takes_in(dir);
  if (names.empty()) throw usage_error("no *.c3d files in \"" + take.file + "\" (its subfolders are not read)");
  std::map<std::string, std::string> logs; // log name → the take it is for
  for (const auto& n : names)
    if (const auto [it, fresh] = logs.emplace(log_name(n), n); !fresh)
      throw usage_error("\"" + it->second + "\" and \"" + n + "\" would share the log \"" + it->first +
                        "\"; rename one of them");
  if (!r.overwrite && fs::exists(out_dir, ec)) {
    std::vector<std::string> there;
    for (const auto& n : names)
      for (const auto& o : {n, log_name(n)})
        if (fs::exists(out_dir / o, ec)) there.push_back(o);
    if (!there.empty())
      throw usage_error("\"" + r.output + "\" already holds " + std::to_string(there.size()) + " of the outputs and logs (" +
                        first_names(there) + "); give --overwrite to replace them, or another folder");
  }
  std::vector<std::string> inputs;
  for (const auto& n : names) inputs.push_back((dir / n).string());
  if (!r.report.empty()) {
    const fs::path report = fs::absolute(r.report, ec).lexically_normal();
    for (const auto& n : names)
      for (const auto& o : {n, log_name(n)})
        if (fs::absolute(out_dir / o, ec).lexically_normal() == report)
          throw usage_error("--report \"" + r.report + "\" is one of the batch's outputs; give another file");
  }
  unsigned jobs = r.jobs.value_or(1);
  if (jobs == 0) jobs = std::max(1u, std::thread::hardware_concurrency());
  jobs = static_cast<unsigned>(std::min<std::size_t>(jobs, names.size()));
  // The report: not an input, and writable (a take that cannot be read fails alone, later);
  // when it goes into OUTDIR, not made yet, that is checked once OUTDIR is there.
  const auto folder_of = [&](const fs::path& p) {
    fs::path a = fs::absolute(p, ec).lexically_normal();
    return a.has_filename() ? a : a.parent_path();
  };
  for (const auto& in : inputs)
    if (!r.report.empty()) refuse_to_overwrite(in, r.report);
  const bool report_in_new_folder = !r.report.empty() && !fs::exists(out_dir, ec) &&
                                    folder_of(fs::absolute(r.report, ec).parent_path()) == folder_of(out_dir);
  if (!r.report.empty() && !report_in_new_folder) check_files({}, {r.report});
  fs::create_directories(out_dir);
  if (report_in_new_folder) check_files({}, {r.report});

  std::cout << r.command << ": " << names.size() << (names.size() == 1 ? " file" : " files") << " (*.c3d in " << take.file
            << "), " << jobs << (jobs == 1 ? " job" : " jobs") << "; outputs and logs (NAME.log) in " << r.output << std::endl;

  std::vector<take_result> results(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) results[i].name = names[i];
  std::mutex mutex;
  std::condition_variable finished_one;
  std::deque<std::size_t> finished; // results done and not yet shown
  std::atomic<std::size_t> next{0};
  const auto start = steady::now();
  const bool terminal = ::isatty(::fileno(stderr)) != 0;
  {
    std::vector<std::jthread> workers;
    for (unsigned k = 0; k < jobs; ++k)
      workers.emplace_back([&] {
        for (std::size_t i = next++; i < results.size(); i = next++) {
          run_one(work, dir, out_dir, results[i]);
          const std::lock_guard lock(mutex);
          finished.push_back(i);
          finished_one.notify_one();
        }
      });
    std::size_t done = 0, failed = 0;
    std::unique_lock lock(mutex);
    while (done < results.size()) {
      finished_one.wait_for(lock, std::chrono::milliseconds(500), [&] { return !finished.empty(); });
      for (; !finished.empty(); finished.pop_front()) {
        const auto& t = results[finished.front()];
        ++done;
        failed += t.ok ? 0 : 1;
        // Not a terminal: one line per file. A terminal: the failures above the bar.
        if (!t.ok) std::cerr << (terminal ? "\r\033[K" : "") << "FAILED  " << t.name << ": " << t.error << '\n';
        else if (!terminal) std::cerr << "ok  " << t.name << "  " << fixed(t.seconds, 1) << " s\n";
      }
      if (terminal)
        std::cerr << '\r'
                  << progress_bar(done, results.size(), failed, std::chrono::duration<double>(steady::now() - start).count())
                  << "\033[K" << std::flush;
    }
    if (terminal) std::cerr << '\n';
  } // the workers join here (all are done)
  const double wall = std::chrono::duration<double>(steady::now() - start).count();

  print_summary(std::cout, results, wall, jobs);
  if (!r.report.empty()) {
    std::ofstream report(r.report);
    report << report_json(r, results, wall, jobs);
    if (!report) throw usage_error("cannot write the report \"" + r.report + "\"");
  }
  std::vector<std::string> failed;
  for (const auto& t : results)
    if (!t.ok) failed.push_back(t.name);
  if (!failed.empty())
    throw usage_error(std::to_string(failed.size()) + " of " + std::to_string(results.size()) + " files failed (" +
                      first_names(failed) + "); their errors are above and in their logs in " + r.output);
}

} // namespace gapless::cli
