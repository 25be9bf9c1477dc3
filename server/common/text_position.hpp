// Line and column of a byte offset in a text, for error messages of the JSON file loaders.
#pragma once

#include <cstddef>
#include <string_view>
#include <utility>

namespace g2u {

/// 1-based line and column of byte offset `byte` in `text` (clamped to the text's end).
inline std::pair<std::size_t, std::size_t> line_col(std::string_view text, std::size_t byte) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

}  // namespace g2u
