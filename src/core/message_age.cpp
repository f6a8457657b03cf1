#include "diff_drive_nav/core/message_age.h"

#include <cmath>
#include <sstream>

namespace diff_drive_nav
{
std::string stalenessError(double stamp, double now, double max_age)
{
  std::ostringstream why;
  if (stamp == 0.0)
    why << "its time is not set (0): cannot tell whether it is current";
  else if (!std::isfinite(stamp))
    why << "its time is not finite";
  else if (now - stamp > max_age)
    why << "its time is " << now - stamp << " s in the past (> " << max_age
        << " s): stale, e.g. replayed from a latched topic after a restart";
  else if (stamp - now > max_age)
    why << "its time is " << stamp - now << " s in the future (> " << max_age << " s)";
  return why.str();
}

std::string predatesError(double stamp, double started)
{
  if (started == 0.0 || stamp >= started)
    return "";
  std::ostringstream why;
  if (!std::isfinite(stamp))
    why << "its time is not finite";
  else
    why << "its time is " << started - stamp
        << " s before this node started: made for an earlier run of it (a latched replay after "
           "a restart)";
  return why.str();
}

}  // namespace diff_drive_nav
