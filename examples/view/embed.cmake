# Writes the bytes of a text file into a C++ header as a char array, so that the file stays
# editable on its own and any content (quotes, backslashes, `)"`, any length) compiles on every
# compiler: no string-literal delimiter to collide with, no string-literal length limit.
#   cmake -DINPUT=page.html -DOUTPUT=page_html.hpp -DNAME=page_html -P embed.cmake
# The header defines gapless::cli::generated::NAME, a std::string_view over the bytes.
foreach(var INPUT OUTPUT NAME)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "embed.cmake: -D${var}=... is required")
  endif()
endforeach()
file(READ "${INPUT}" hex HEX)
if(hex STREQUAL "")
  message(FATAL_ERROR "embed.cmake: ${INPUT} is empty")
endif()
# 16 bytes a line: "3c21" -> "'\x3c','\x21',".
string(REPEAT "[0-9a-f][0-9a-f]" 16 sixteen_bytes)
string(REGEX REPLACE "(${sixteen_bytes})" "\\1\n" hex "${hex}")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," bytes "${hex}")
get_filename_component(source_name "${INPUT}" NAME)
file(WRITE "${OUTPUT}.tmp" "// SPDX-License-Identifier: MIT
// Generated from ${source_name} by embed.cmake at build time; edit ${source_name} instead.
#pragma once
#include <string_view>

namespace gapless::cli::generated {

inline constexpr char ${NAME}_bytes[] = {
${bytes}
};
inline constexpr std::string_view ${NAME}{${NAME}_bytes, sizeof ${NAME}_bytes};

} // namespace gapless::cli::generated
")
# Rewrite only on change, so an unchanged page does not rebuild the tool.
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.tmp")
