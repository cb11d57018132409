#pragma once
// The message of the InputError a piece of input handling throws, for the bad-input unit tests.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "core/Error.h"

namespace dembreak::testing {

/// The message of the InputError that `f` throws (a test failure when it throws none).
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return {};
}

}  // namespace dembreak::testing

/// A failure unless the string `text` contains `part`, showing both.
#define EXPECT_CONTAINS(text, part)                                                                  \
  do {                                                                                               \
    const std::string text_ = (text);                                                                \
    EXPECT_NE(text_.find(part), std::string::npos) << "'" << text_ << "' does not contain '" << (part) \
                                                   << "'";                                            \
  } while (false)
