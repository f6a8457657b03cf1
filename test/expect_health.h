/// \file
/// The checks of a /diagnostics verdict (core/driver_health.h, core/node_health.h) shared by the
/// health gtests: its level and its message (or a part of it), both printed when they are not.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "diff_drive_nav/core/driver_health.h"

namespace diff_drive_nav
{
/// Whether report is at level and its message holds text.
inline ::testing::AssertionResult reportSays(const HealthReport& report, HealthLevel level,
                                             const std::string& text)
{
  if (report.level == level && report.message.find(text) != std::string::npos)
  {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << "level " << static_cast<int>(report.level) << " \"" << report.message
         << "\", expected level " << static_cast<int>(level) << " holding \"" << text << "\"";
}

/// Whether report is at level with exactly message.
inline ::testing::AssertionResult reportIs(const HealthReport& report, HealthLevel level,
                                           const std::string& message)
{
  if (report.level == level && report.message == message)
  {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << "level " << static_cast<int>(report.level) << " \"" << report.message
         << "\", expected level " << static_cast<int>(level) << " \"" << message << "\"";
}
}  // namespace diff_drive_nav
