// SPDX-License-Identifier: MIT
// gapless — command-line front end of the gapless library.
#include <exception>
#include <filesystem>
#include <iostream>
#include <new>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "cli.hpp"

namespace {

/// One line: newlines and tabs of a message become spaces.
std::string one_line(std::string s) {
  for (char& ch : s)
    if (ch == '\n' || ch == '\r' || ch == '\t') ch = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

int error(const std::string& message) {
  std::cerr << "gapless: error: " << one_line(message) << '\n';
  return 1;
}

/// True for "--max-gap: must ..." or "MARKER: must ...": an option (or a positional name in
/// capitals), a colon, and a sentence that starts with "must".
bool is_our_check(const std::string& what) {
  const auto colon = what.find(": ");
  if (colon == std::string::npos || colon == 0 || what.compare(colon + 2, 5, "must ") != 0) return false;
  const std::string_view name(what.data(), colon);
  const auto in = [](char c, bool option) {
    return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || (option && (c == '-' || (c >= 'a' && c <= 'z')));
  };
  const bool option = name.size() >= 2 && name[0] == '-';
  for (std::size_t i = option ? 1 : 0; i < name.size(); ++i)
    if (!in(name[i], option)) return false;
  return true;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"gapless: repair optical motion-capture recordings and splice signs into sentences (C3D in, C3D out)", "gapless"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "gapless 0.1.0");
  gapless::cli::add_info(app);
  gapless::cli::add_convert(app);
  gapless::cli::add_fill(app);
  gapless::cli::add_filter(app);
  gapless::cli::add_clean(app);
  gapless::cli::add_segment(app);
  gapless::cli::add_splice(app);
  gapless::cli::add_compare(app);
  gapless::cli::add_synth(app);
  gapless::cli::add_demo(app);
  gapless::cli::add_plot(app);
  gapless::cli::add_view(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ValidationError& e) {
    // "--max-gap: must be a whole number ..." (the checks of checks.hpp) reads as a sentence.
    // Plain string tests, not <regex>: GCC 12's regex compiler trips -Wmaybe-uninitialized
    // under the sanitizer build.
    if (const std::string what = e.what(); is_our_check(what)) {
      const auto colon = what.find(": ");
      return error(what.substr(0, colon) + " " + what.substr(colon + 2));
    }
    return app.exit(e) == 0 ? 0 : 1;
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 1;
  } catch (const gapless::cli::usage_error& e) {
    return error(e.what());
  } catch (const nlohmann::json::exception& e) {
    // "[json.exception.type_error.302] type must be number, but is string": the words only.
    std::string what = e.what();
    if (const auto close = what.find("] "); what.starts_with("[json.exception.") && close != std::string::npos)
      what = what.substr(close + 2);
    return error("unexpected JSON content: " + what);
  } catch (const std::filesystem::filesystem_error& e) {
    std::string what = "cannot access \"" + e.path1().string() + "\"";
    if (!e.path2().empty()) what += " or \"" + e.path2().string() + "\"";
    return error(what + ": " + e.code().message());
  } catch (const std::bad_alloc&) {
    return error("out of memory: the input asks for more memory than this machine has");
  } catch (const std::exception& e) {
    return error(e.what());
  } catch (...) {
    return error("unexpected failure (not a standard exception); please report how to reproduce it");
  }
  return 0;
}
