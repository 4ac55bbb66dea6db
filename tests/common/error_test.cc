// The error type users' mistakes travel in, and the exit statuses that
// scripts and CI rely on (README: 0 done, 1 a failure, 2 bad input).
#include "lavender/common/error.h"

#include <string>

#include <gtest/gtest.h>

namespace lavender {
namespace {

TEST(InputError, IsARuntimeErrorThatKeepsItsMessage) {
  const std::string message = "worlds/a.yaml: rows.pitch_m: must be > 0, got -0.8";
  try {
    throw InputError(message);
  } catch (const std::runtime_error& e) {  // callers that catch runtime_error still see it
    EXPECT_EQ(e.what(), message);
    EXPECT_NE(dynamic_cast<const InputError*>(&e), nullptr);
    return;
  }
  FAIL() << "InputError was not caught as std::runtime_error";
}

TEST(InputError, IsNotCaughtAsALogicError) {
  // Defects (std::logic_error, std::invalid_argument) must stay apart from bad input.
  EXPECT_THROW(
      {
        try {
          throw InputError("x");
        } catch (const std::logic_error&) {
        }
      },
      InputError);
}

TEST(ExitStatus, DocumentedValues) {
  EXPECT_EQ(kExitOk, 0);
  EXPECT_EQ(kExitFailure, 1);
  EXPECT_EQ(kExitBadInput, 2);
}

}  // namespace
}  // namespace lavender
