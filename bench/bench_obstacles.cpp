// Benchmark of the stop for unplanned obstacles: its figures, ROS-free: the loop of
// test/obstacle_loop.h (ideal actuation, 10 Hz laser with the default noise, controller 50 Hz,
// default obstacle parameters) on straight rest-to-rest trajectories. Prints
//   1. stopping distance against speed: a post placed so that braking starts at the
//      trajectory's peak speed; the robot's speed when the cap starts to bind, the distance it
//      then travels to rest, the analytic stopping distance v L + v^2 / (2 a), and the gap left
//      to contact;
//   2. time lost to a temporary obstacle: a post removed W seconds after the robot stopped,
//      arrival time against the same trajectory without it.
// Measures only; asserts nothing. Usage: bench_obstacles
#include <cmath>
#include <cstdio>
#include <memory>

#include "../test/obstacle_loop.h"
#include "../test/reference_curves.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kPostRadius = 0.1;   // [m]
constexpr double kTimeLimit = 120.0;  // [s] simulated, per run

double contactX(double post_x)
{
  return post_x - kPostRadius - SimulationParams().robot.robot_radius;
}

void stoppingDistanceAgainstSpeed()
{
  const ObstacleGuardParams p;
  std::printf("1. Stopping distance against speed (deceleration %.2f m/s^2, latency %.2f s)\n",
              p.deceleration, p.latency);
  std::printf("   peak v | v at braking | braking distance | v L + v^2/2a | gap to contact\n");
  for (double peak = 0.1; peak < 0.55; peak += 0.1)
  {
    const double length = 8.0;
    // Rest-to-rest cubic: peak speed 1.5 L / T at x = L / 2; braking should start there.
    ObstacleLoop loop(std::make_shared<StraightReference>(length, 1.5 * length / peak));
    const double post_x = length / 2.0 + stoppingDistance(peak, p.deceleration, p.latency) +
                          p.stop_distance + p.corridor_margin + kPostRadius +
                          SimulationParams().robot.robot_radius;
    loop.simulation().obstacles().add(Obstacle::circle("post", post_x, 0.0, kPostRadius));
    loop.runUntil([&](ControlPhase) { return loop.cap() < loop.plannedSpeed(); }, kTimeLimit);
    const double start_x = loop.simulation().pose().x;
    const double start_v = loop.simulation().twist().v;
    loop.runUntil([&](ControlPhase) { return loop.guard().state() == GuardState::kStopped; },
                  kTimeLimit);
    loop.runUntil([](ControlPhase) { return false; }, loop.time() + 3.0);  // settle
    const double stop_x = loop.simulation().pose().x;
    std::printf("   %.2f   | %.3f m/s    | %.3f m          | %.3f m      | %.3f m%s\n", peak,
                start_v, stop_x - start_x, stoppingDistance(start_v, p.deceleration, p.latency),
                contactX(post_x) - stop_x, loop.simulation().contacts() ? "  CONTACT" : "");
  }
}

/// Arrival time [s] on 4 m in 12 s; with a post at 2.5 m removed `wait` s after the stop
/// (wait < 0: no post).
double arrivalTime(double wait)
{
  ObstacleLoop loop(std::make_shared<StraightReference>(4.0, 12.0));
  if (wait >= 0.0)
  {
    loop.simulation().obstacles().add(Obstacle::circle("post", 2.5, 0.0, kPostRadius));
    loop.runUntil([&](ControlPhase) { return loop.guard().state() == GuardState::kStopped; },
                  kTimeLimit);
    loop.runUntil([](ControlPhase) { return false; }, loop.time() + wait);
    loop.simulation().obstacles().remove("post");
  }
  loop.runUntil([](ControlPhase phase) { return phase == ControlPhase::kReached; }, kTimeLimit);
  return loop.time();
}

void timeLostToATemporaryObstacle()
{
  const double nominal = arrivalTime(-1.0);
  std::printf(
      "\n2. Time lost to a temporary obstacle (4 m in 12 s, peak 0.5 m/s; post at 2.5 m)\n");
  std::printf("   no obstacle: arrival at %.2f s\n", nominal);
  std::printf("   wait after the stop | arrival | time lost | lost - wait\n");
  for (const double wait : {0.0, 1.0, 2.0, 5.0, 10.0})
  {
    const double arrival = arrivalTime(wait);
    std::printf("   %5.1f s             | %6.2f s | %6.2f s  | %5.2f s\n", wait, arrival,
                arrival - nominal, arrival - nominal - wait);
  }
}
}  // namespace
}  // namespace diff_drive_nav

int main()
{
  diff_drive_nav::stoppingDistanceAgainstSpeed();
  diff_drive_nav::timeLostToATemporaryObstacle();
  return 0;
}
