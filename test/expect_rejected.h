/// \file
/// The one way the unit tests check that bad input is rejected by name: the call must throw
/// std::invalid_argument, and its message must contain the given text (the parameter or field
/// it names, or the rule it states); invalidArgumentMessage() for the whole message.
#pragma once

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace diff_drive_nav
{
/// Expects body() to throw std::invalid_argument whose message contains needle.
template <typename Body>
void expectInvalidArgumentNaming(Body body, const std::string& needle)
{
  try
  {
    body();
    ADD_FAILURE() << "expected a std::invalid_argument naming '" << needle << "'";
  }
  catch (const std::invalid_argument& error)
  {
    EXPECT_NE(std::string(error.what()).find(needle), std::string::npos) << error.what();
  }
}

/// The message of the std::invalid_argument that body() throws ("" when it throws none), for
/// tests that look at the whole message or at several parts of it.
template <typename Body>
std::string invalidArgumentMessage(Body body)
{
  try
  {
    body();
  }
  catch (const std::invalid_argument& error)
  {
    return error.what();
  }
  return "";
}

/// Expects params.validate() to reject the parameters, naming needle.
template <typename Params>
void expectRejected(const Params& params, const std::string& needle)
{
  expectInvalidArgumentNaming([&params] { params.validate(); }, needle);
}

}  // namespace diff_drive_nav
