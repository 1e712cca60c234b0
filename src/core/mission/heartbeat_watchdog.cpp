#include "uav_mdp_nav/core/mission/heartbeat_watchdog.h"

#include <cstdio>

namespace uav_mdp_nav
{
namespace core
{
HeartbeatVerdict judgeHeartbeat(std::optional<double> last_arrival_s, double now_s, double timeout_s)
{
  HeartbeatVerdict verdict;
  if (!last_arrival_s)
  {
    verdict.reason = "no heartbeat received yet";
    return verdict;
  }
  verdict.ever = true;
  verdict.age_s = now_s - *last_arrival_s;
  char text[160];
  if (verdict.age_s < 0.0)
  {
    std::snprintf(text, sizeof(text), "the clock went back %.3f s past the last heartbeat", -verdict.age_s);
    verdict.reason = text;
  }
  else if (verdict.age_s > timeout_s)
  {
    std::snprintf(text, sizeof(text), "heartbeat lost: the last arrived %.3f s ago (heartbeat_timeout_s %.3f)",
                  verdict.age_s, timeout_s);
    verdict.reason = text;
  }
  else
  {
    verdict.pass = true;
  }
  return verdict;
}

}  // namespace core
}  // namespace uav_mdp_nav
