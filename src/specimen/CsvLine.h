#pragma once
// Reading the CSV files a user gives (size-distribution tables, placed balls): blank-trimmed
// fields, and lines quoted in error messages so that a binary file given by mistake does not
// write raw bytes to the terminal.
#include <string>

namespace dembreak {

/// `s` without leading and trailing blanks, tabs and carriage returns.
inline std::string trim_blanks(std::string s) {
  s.erase(0, s.find_first_not_of(" \t\r"));
  s.erase(s.find_last_not_of(" \t\r") + 1);
  return s;
}

/// A line quoted in a message: at most 60 characters, other than printable ASCII shown as '?'.
inline std::string quoted_line(const std::string& text) {
  std::string out = trim_blanks(text).substr(0, 60);
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
  return text.size() > 60 ? out + "…" : out;
}

}  // namespace dembreak
