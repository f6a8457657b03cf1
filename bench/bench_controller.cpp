// Benchmark of the controller's figures, two plants measured in the same run:
//   ideal  : the body follows cmd_vel exactly (DiffDriveSimulation::stepTwist);
//   motors : the motor driver's chain (WheelSpeedController: PI loops at 100 Hz) driving the
//            DC motor models (DiffDriveSimulation::stepMotors) with the default constants.
// Physics at 400 Hz, controller at 50 Hz, the controller sees the true pose. Prints
//   1. point_to_point and lyapunov from 100 random start poses: final position / heading error
//      (max, median), time to goal (median, max), runs within the default tolerances;
//   2. tracking of a figure-8 at 0.5 m/s peak: RMS and max position error;
//   3. turns in place to a goal's heading: time against the time-optimal turn of the limits;
//   4. compute time per control cycle;
//   5. the end of a trajectory: from the reference's end to "reached", against the time-optimal
//      final turn, and the turn rate commanded away from the final heading on the way;
//   6. the start of a trajectory with a turn in place: the time to goal against the time-optimal
//      turn plus the trajectory's duration, the robot's largest distance from the line.
// Errors are also printed as the ratio motors / ideal, compute time against a bare evaluation
// of the tracking law. Measures only; asserts nothing.
// Usage: bench_controller [--csv DIR]   (also controller_goals.csv, one row per run,
// controller_figure8.csv, the tracked path and its error against time, and
// controller_turns.csv, one row per turn, controller_trajectory_ends.csv, one row per trajectory
// end, controller_trajectory_starts.csv, one row per start; see bench_csv.h)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

#include "../test/reference_curves.h"
#include "bench_csv.h"
#include "diff_drive_nav/core/angles.h"
#include "diff_drive_nav/core/control_laws.h"
#include "diff_drive_nav/core/diff_drive_simulation.h"
#include "diff_drive_nav/core/motion_controller.h"
#include "diff_drive_nav/core/spline_reference.h"
#include "diff_drive_nav/core/twist_limiter.h"
#include "diff_drive_nav/core/wheel_speed_controller.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kPhysicsPeriod = 1.0 / 400.0;  // [s]
constexpr int kDriverDivider = 4;               // driver at 100 Hz
constexpr int kControllerDivider = 8;           // controller at 50 Hz
constexpr double kControlPeriod = kControllerDivider * kPhysicsPeriod;
constexpr double kSettleTime = 1.0;  // simulated after "reached", then the error is taken [s]

enum class Plant
{
  kIdeal,
  kMotors
};

const char* name(Plant plant)
{
  return plant == Plant::kIdeal ? "ideal " : "motors";
}

/// The simulated robot below cmd_vel: either plant, stepped at the physics rate.
class Robot
{
public:
  Robot(Plant plant, const Pose2D& start)
      : plant_(plant),
        simulation_(SimulationParams(), start),
        driver_(RobotParams(), PiParams(), AccelerationLimits())
  {
  }

  /// Advances one controller period with the command held.
  void run(const Twist2D& command)
  {
    for (int tick = 0; tick < kControllerDivider; ++tick)
    {
      if (plant_ == Plant::kIdeal)
      {
        simulation_.stepTwist(command, kPhysicsPeriod);
        continue;
      }
      if (tick % kDriverDivider == 0)
        voltages_ = driver_.update(command, simulation_.measuredWheelSpeeds(),
                                   kDriverDivider * kPhysicsPeriod);
      simulation_.stepMotors(voltages_, kPhysicsPeriod);
    }
  }

  const Pose2D& pose() const { return simulation_.pose(); }

private:
  Plant plant_;
  DiffDriveSimulation simulation_;
  WheelSpeedController driver_;
  WheelVoltages voltages_;
};

double median(std::vector<double> values)
{
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

double maximum(const std::vector<double>& values)
{
  return *std::max_element(values.begin(), values.end());
}

struct GoalFigures
{
  double max_position = 0.0, median_position = 0.0;  // [m]
  double max_heading = 0.0, median_heading = 0.0;    // [rad]
  double median_time = 0.0, max_time = 0.0;          // [s]
  int within_tolerance = 0;
  int runs = 0;
};

GoalFigures goalRuns(Plant plant, ControlMode mode, std::ostream& csv)
{
  constexpr int kRuns = 100;
  constexpr double kTimeout = 60.0;  // [s] simulated
  std::mt19937 generator(42);        // the same 100 start poses for every plant and mode
  std::uniform_real_distribution<double> distance(0.5, 3.0);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  const Pose2D goal{0.0, 0.0, 0.0};
  ControllerParams params;
  params.mode = mode;
  std::vector<double> positions, headings, times;
  GoalFigures figures;
  for (int run = 0; run < kRuns; ++run)
  {
    const double bearing = angle(generator), radius = distance(generator);
    const Pose2D start{radius * std::cos(bearing), radius * std::sin(bearing), angle(generator)};
    Robot robot(plant, start);
    MotionController controller(params);
    controller.setGoal(goal);
    double t = 0.0, reached_at = -1.0;
    for (; t < kTimeout; t += kControlPeriod)
    {
      const ControllerOutput output = controller.update(robot.pose(), t);
      if (output.goal_reached && reached_at < 0.0)
        reached_at = t;
      if (reached_at >= 0.0 && t > reached_at + kSettleTime)
        break;
      robot.run(output.command);
    }
    const double position_error = std::hypot(robot.pose().x - goal.x, robot.pose().y - goal.y);
    const double heading_error = std::abs(angleDifference(robot.pose().theta, goal.theta));
    positions.push_back(position_error);
    headings.push_back(heading_error);
    times.push_back(reached_at >= 0.0 ? reached_at : kTimeout);
    csv << toString(mode) << ',' << name(plant) << ',' << run << ',' << position_error << ','
        << heading_error << ',' << times.back() << '\n';
    if (reached_at >= 0.0 && position_error < params.xy_tolerance &&
        heading_error < params.yaw_tolerance)
      ++figures.within_tolerance;
  }
  figures.runs = kRuns;
  figures.max_position = maximum(positions);
  figures.median_position = median(positions);
  figures.max_heading = maximum(headings);
  figures.median_heading = median(headings);
  figures.median_time = median(times);
  figures.max_time = maximum(times);
  return figures;
}

struct TrackingFigures
{
  double rms = 0.0, max = 0.0;  // steady state, from the second lap on [m]
  double start_max = 0.0;       // first lap, including the start from rest [m]
};

TrackingFigures figureEight(Plant plant, std::ostream& csv)
{
  constexpr int kLaps = 3;
  const FigureEightReference probe(1.5, 0.5, 1.0);
  const double period = probe.period();
  auto reference = std::make_shared<FigureEightReference>(1.5, 0.5, kLaps * period);
  Robot robot(plant, reference->at(0.0).pose);  // on the reference, at rest
  MotionController controller{ControllerParams()};
  controller.setTrajectory(reference, 0.0, 0.0);
  TrackingFigures figures;
  double sum_squared = 0.0;
  int samples = 0;
  for (double t = 0.0; t < kLaps * period; t += kControlPeriod)
  {
    const ControllerOutput output = controller.update(robot.pose(), t);
    const double error = std::hypot(output.tracking.e1, output.tracking.e2);
    const Pose2D goal = reference->at(t).pose;
    csv << name(plant) << ',' << t << ',' << goal.x << ',' << goal.y << ',' << robot.pose().x << ','
        << robot.pose().y << ',' << error << '\n';
    if (t < period)
    {
      figures.start_max = std::max(figures.start_max, error);
    }
    else
    {
      figures.max = std::max(figures.max, error);
      sum_squared += error * error;
      ++samples;
    }
    robot.run(output.command);
  }
  figures.rms = std::sqrt(sum_squared / samples);
  return figures;
}

/// Mean wall time of fn() over many calls [ns].
template <typename Function>
double nanosecondsPerCall(Function fn)
{
  constexpr int kCalls = 200000;
  const auto begin = std::chrono::steady_clock::now();
  for (int i = 0; i < kCalls; ++i)
    fn(i);
  const auto end = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::nano>(end - begin).count() / kCalls;
}

void computeTime()
{
  // A spline through 20 waypoints, as a planner's path would give.
  std::vector<double> times;
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 20; ++i)
  {
    times.push_back(2.0 * i);
    points.emplace_back(0.5 * i, 0.3 * std::sin(0.7 * i));
  }
  auto spline = std::make_shared<SplineReference>(fitRestToRestTrajectory(times, points, 0.0));
  const double duration = spline->duration();
  MotionController tracker{ControllerParams()};
  tracker.setTrajectory(spline, 0.0, 0.0);
  volatile double sink = 0.0;
  const double law_ns = nanosecondsPerCall(
      [&](int i)
      {
        const double t = std::fmod(i * 1e-4, duration);
        const ReferenceState reference{{0.5 * t, 0.1, 0.0}, 0.3, 0.1};
        const TrackingError error = trackingError({0.5 * t + 0.01, 0.11, 0.02}, reference.pose);
        sink = sink + trackingLaw(error, reference, TrackingGains()).v;
      });
  const double cycle_ns = nanosecondsPerCall(
      [&](int i)
      {
        const double t = std::fmod(i * 1e-4, duration - 1.0);
        const ReferenceState reference = spline->at(t);
        Pose2D pose = reference.pose;
        pose.x += 0.01;
        sink = sink + tracker.update(pose, t).command.v;
      });
  MotionController pointer{ControllerParams()};
  pointer.setGoal({1e6, 0.0, 0.0});  // never reached: every call runs the law
  const double point_ns = nanosecondsPerCall(
      [&](int i) {
        sink = sink + pointer.update({1e-3 * i, 0.0, 0.0}, 1e-4 * i).command.v;
      });
  std::printf("\n4. Compute time per control cycle (baseline: bare trackingError + trackingLaw)\n");
  std::printf("   baseline                 %8.1f ns   1.0x\n", law_ns);
  std::printf("   tracking cycle (spline)  %8.1f ns  %5.1fx   %.5f %% of the 20 ms period\n",
              cycle_ns, cycle_ns / law_ns, 100.0 * cycle_ns * 1e-9 / kControlPeriod);
  std::printf("   point_to_point cycle     %8.1f ns  %5.1fx   %.5f %% of the 20 ms period\n",
              point_ns, point_ns / law_ns, 100.0 * point_ns * 1e-9 / kControlPeriod);
}

/// The fastest rest-to-rest turn by `angle` under a rate and an acceleration limit [s].
double timeOptimalTurn(double angle, double rate, double acceleration)
{
  if (angle < rate * rate / acceleration)
    return 2.0 * std::sqrt(angle / acceleration);  // the rate limit is never reached
  return angle / rate + rate / acceleration;
}

struct TurnFigures
{
  double stop_time = 0.0;      ///< Until the command stops turning [s]
  double reached_time = -1.0;  ///< Until "reached" (the robot at rest), -1: never [s]
  double heading_error = 0.0;  ///< At rest [rad]
};

/// A turn in place by `angle` at the goal's position, the goal heading 0.
TurnFigures turnRun(Plant plant, double angle)
{
  constexpr double kTimeout = 10.0;  // [s] simulated
  ControllerParams params;
  params.mode = ControlMode::kPointToPoint;
  Robot robot(plant, {0.0, 0.0, angle});
  MotionController controller(params);
  controller.setGoal({0.0, 0.0, 0.0});
  TurnFigures figures;
  bool turning = false;
  for (double t = 0.0; t < kTimeout; t += kControlPeriod)
  {
    const ControllerOutput output = controller.update(robot.pose(), t);
    if (output.command.omega != 0.0)
      turning = true;
    else if (turning && figures.stop_time == 0.0)
      figures.stop_time = t;
    if (output.goal_reached)
    {
      figures.reached_time = t;
      break;
    }
    robot.run(output.command);
  }
  figures.heading_error = std::abs(angleDifference(robot.pose().theta, 0.0));
  return figures;
}

void turnFigures(std::ostream& csv)
{
  const TwistLimits limits = ControllerParams().limits;
  std::printf(
      "\n3. Turns in place at the goal (point_to_point), against the time-optimal turn at %.1f "
      "rad/s and %.1f rad/s^2\n",
      limits.max_angular_speed, limits.acceleration.max_angular);
  std::printf("   angle  plant   optimum   turn   ratio   reached   yaw error\n");
  for (const double angle : {0.1, 0.5, 1.0, 2.0, 2.6, 3.1})
  {
    const double optimum =
        timeOptimalTurn(angle, limits.max_angular_speed, limits.acceleration.max_angular);
    for (const Plant plant : {Plant::kIdeal, Plant::kMotors})
    {
      const TurnFigures f = turnRun(plant, angle);
      std::printf("   %4.1f   %s  %5.2f s  %5.2f s  %5.2f  %6.2f s  %7.3f deg\n", angle,
                  name(plant), optimum, f.stop_time, f.stop_time / optimum, f.reached_time,
                  f.heading_error * 180.0 / M_PI);
      csv << angle << ',' << name(plant) << ',' << optimum << ',' << f.stop_time << ','
          << f.reached_time << ',' << f.heading_error << '\n';
    }
  }
}

/// A straight line along +x at a trapezoidal speed profile: from rest at `acceleration` to
/// `speed`, and braking at `acceleration` to rest at `length`, as the generator's rest-to-rest
/// trajectories do at their ends.
class TrapezoidLine : public ReferenceTrajectory
{
public:
  TrapezoidLine(double length, double speed, double acceleration)
      : length_(length), speed_(speed), acceleration_(acceleration)
  {
    ramp_ = speed / acceleration;
    cruise_ = length / speed - ramp_;
  }
  double duration() const override { return 2.0 * ramp_ + cruise_; }
  ReferenceState at(double t) const override
  {
    t = std::clamp(t, 0.0, duration());
    const double braking = std::max(0.0, t - ramp_ - cruise_);
    const double v = std::min({speed_, acceleration_ * t, speed_ - acceleration_ * braking});
    double x = 0.0;
    if (t < ramp_)
      x = 0.5 * acceleration_ * t * t;
    else if (braking <= 0.0)
      x = 0.5 * speed_ * ramp_ + speed_ * (t - ramp_);
    else
      x = length_ - 0.5 * v * v / acceleration_;
    return {{x, 0.0, 0.0}, v, 0.0};
  }

private:
  double length_, speed_, acceleration_;
  double ramp_ = 0.0, cruise_ = 0.0;
};

struct EndFigures
{
  double end_gap = 0.0;       ///< Robot to the trajectory's end when the reference stops [m]
  double reached_after = -1;  ///< From the reference's end to "reached", -1: never [s]
  double wrong_way = 0.0;     ///< Peak turn rate away from the final heading after the end [rad/s]
  double position_error = 0.0, heading_error = 0.0;  ///< At rest [m], [rad]
};

/// Tracks a 2 m line at 0.5 m/s and 0.5 m/s^2 that ends `final_turn` off the final heading,
/// the controller seeing the pose `latency` control periods late (as the node sees it through
/// odometry and tf, which makes the robot lag its reference further).
EndFigures trajectoryEnd(Plant plant, double final_turn, int latency)
{
  constexpr double kTimeout = 20.0;  // [s] simulated
  auto line = std::make_shared<TrapezoidLine>(2.0, 0.5, 0.5);
  const Pose2D end = line->at(line->duration()).pose;
  Robot robot(plant, line->at(0.0).pose);
  MotionController controller{ControllerParams()};
  controller.setControlPeriod(kControlPeriod);
  controller.setTrajectory(line, 0.0, final_turn);
  std::vector<Pose2D> history;  // the true pose at the start of each cycle
  EndFigures figures;
  bool ended = false;
  for (double t = 0.0; t < kTimeout; t += kControlPeriod)
  {
    history.push_back(robot.pose());
    const int seen = std::max(0, static_cast<int>(history.size()) - 1 - latency);
    const ControllerOutput output =
        controller.update(history[seen], t, t - (history.size() - 1 - seen) * kControlPeriod);
    if (!ended && output.phase != ControlPhase::kTracking)
    {
      ended = true;
      figures.end_gap = std::hypot(robot.pose().x - end.x, robot.pose().y - end.y);
    }
    if (ended)
    {
      const double still_to_turn = angleDifference(final_turn, robot.pose().theta);
      if (std::abs(still_to_turn) > ControllerParams().yaw_tolerance)
        figures.wrong_way =
            std::max(figures.wrong_way, -std::copysign(1.0, still_to_turn) * output.command.omega);
    }
    if (output.goal_reached)
    {
      figures.reached_after = t - line->duration();
      break;
    }
    robot.run(output.command);
  }
  figures.position_error = std::hypot(robot.pose().x - end.x, robot.pose().y - end.y);
  figures.heading_error = std::abs(angleDifference(robot.pose().theta, final_turn));
  return figures;
}

void trajectoryEndFigures(std::ostream& csv)
{
  const TwistLimits limits = ControllerParams().limits;
  std::printf(
      "\n5. The end of a trajectory (tracking, a 2 m line at 0.5 m/s, braking at 0.5 m/s^2), "
      "then the final turn:\n   from the reference's end to \"reached\", against the "
      "time-optimal turn; the pose 0 or 1 control period late\n");
  std::printf(
      "   turn  plant  late  gap at end  optimum  reached after  overhead  wrong-way rate  "
      "pos error  yaw error\n");
  for (const double turn : {0.0, 1.5708, -1.5708, 3.1})
  {
    const double optimum = std::abs(turn) > 0.0
                               ? timeOptimalTurn(std::abs(turn), limits.max_angular_speed,
                                                 limits.acceleration.max_angular)
                               : 0.0;
    for (const Plant plant : {Plant::kIdeal, Plant::kMotors})
    {
      for (const int latency : {0, 1})
      {
        const EndFigures f = trajectoryEnd(plant, turn, latency);
        std::printf(
            "   %5.2f %s  %d   %7.2f mm  %5.2f s  %8.2f s    %6.2f s  %8.2f rad/s  %6.2f mm  "
            "%6.3f deg\n",
            turn, name(plant), latency, 1e3 * f.end_gap, optimum, f.reached_after,
            f.reached_after - optimum, f.wrong_way, 1e3 * f.position_error,
            f.heading_error * 180.0 / M_PI);
        csv << turn << ',' << name(plant) << ',' << latency << ',' << f.end_gap << ',' << optimum
            << ',' << f.reached_after << ',' << f.wrong_way << ',' << f.position_error << ','
            << f.heading_error << '\n';
      }
    }
  }
}

struct StartFigures
{
  double reached = -1.0;        ///< Time to "reached" from the start, -1: never [s]
  double max_deviation = 0.0;   ///< Largest distance of the robot from the line [m]
  double max_lag = 0.0;         ///< Largest distance of the robot behind its reference [m]
  double position_error = 0.0;  ///< At rest [m]
};

/// Tracks the 2 m line of section 5 from its start, the robot facing `start_turn` off it.
StartFigures trajectoryStart(Plant plant, double start_turn, int latency)
{
  constexpr double kTimeout = 20.0;  // [s] simulated
  auto line = std::make_shared<TrapezoidLine>(2.0, 0.5, 0.5);
  const Pose2D end = line->at(line->duration()).pose;
  Robot robot(plant, {0.0, 0.0, start_turn});
  MotionController controller{ControllerParams()};
  controller.setControlPeriod(kControlPeriod);
  controller.setTrajectory(line, 0.0, 0.0);
  std::vector<Pose2D> history;
  StartFigures figures;
  for (double t = 0.0; t < kTimeout; t += kControlPeriod)
  {
    history.push_back(robot.pose());
    const int seen = std::max(0, static_cast<int>(history.size()) - 1 - latency);
    const ControllerOutput output =
        controller.update(history[seen], t, t - (history.size() - 1 - seen) * kControlPeriod);
    figures.max_deviation = std::max(figures.max_deviation, std::abs(robot.pose().y));
    if (output.phase == ControlPhase::kTracking)
      figures.max_lag = std::max(figures.max_lag, output.reference.pose.x - robot.pose().x);
    if (output.goal_reached)
    {
      figures.reached = t;
      break;
    }
    robot.run(output.command);
  }
  figures.position_error = std::hypot(robot.pose().x - end.x, robot.pose().y - end.y);
  return figures;
}

void trajectoryStartFigures(std::ostream& csv)
{
  const TwistLimits limits = ControllerParams().limits;
  auto line = std::make_shared<TrapezoidLine>(2.0, 0.5, 0.5);
  std::printf(
      "\n6. The start of a trajectory (the line of 5, %.2f s) after a turn in place: time to "
      "\"reached\"\n   against the time-optimal turn plus the trajectory's duration; the robot's "
      "largest distance from\n   the line and behind its reference while tracking\n",
      line->duration());
  std::printf(
      "   turn  plant  late  optimum  reached   overhead  off the line  behind ref  pos error\n");
  for (const double turn : {0.6, 1.5708, 3.1})
  {
    const double optimum =
        timeOptimalTurn(turn, limits.max_angular_speed, limits.acceleration.max_angular) +
        line->duration();
    for (const Plant plant : {Plant::kIdeal, Plant::kMotors})
    {
      for (const int latency : {0, 1})
      {
        const StartFigures f = trajectoryStart(plant, turn, latency);
        std::printf("   %4.2f  %s  %d   %5.2f s  %5.2f s  %6.2f s  %8.2f mm  %7.2f mm  %6.2f mm\n",
                    turn, name(plant), latency, optimum, f.reached, f.reached - optimum,
                    1e3 * f.max_deviation, 1e3 * f.max_lag, 1e3 * f.position_error);
        csv << turn << ',' << name(plant) << ',' << latency << ',' << optimum << ',' << f.reached
            << ',' << f.max_deviation << ',' << f.max_lag << ',' << f.position_error << '\n';
      }
    }
  }
}

void goalFigures(std::ostream& csv)
{
  std::printf("1. Goals from 100 random start poses (0.5..3 m away, any heading; seed 42)\n");
  std::printf(
      "   law            plant   pos max   pos med   yaw max   yaw med   t med   t max"
      "   in tol   pos max ratio motors/ideal\n");
  for (const ControlMode mode : {ControlMode::kPointToPoint, ControlMode::kLyapunov})
  {
    const GoalFigures ideal = goalRuns(Plant::kIdeal, mode, csv);
    for (const Plant plant : {Plant::kIdeal, Plant::kMotors})
    {
      const GoalFigures f = plant == Plant::kIdeal ? ideal : goalRuns(plant, mode, csv);
      std::printf(
          "   %-14s %s %7.2f mm %6.2f mm %6.3f deg %6.3f deg %5.1f s %5.1f s %4d/%d  %6.2f\n",
          toString(mode).c_str(), name(plant), 1e3 * f.max_position, 1e3 * f.median_position,
          f.max_heading * 180.0 / M_PI, f.median_heading * 180.0 / M_PI, f.median_time, f.max_time,
          f.within_tolerance, f.runs, f.max_position / ideal.max_position);
    }
  }
}

void trackingFigures(std::ostream& csv)
{
  std::printf(
      "\n2. Tracking a figure-8 (1.5 m x 1.5 m lobes, 0.5 m/s peak), 3 laps from rest on "
      "the reference\n");
  const TrackingFigures ideal = figureEight(Plant::kIdeal, csv);
  const TrackingFigures motors = figureEight(Plant::kMotors, csv);
  for (const Plant plant : {Plant::kIdeal, Plant::kMotors})
  {
    const TrackingFigures& f = plant == Plant::kIdeal ? ideal : motors;
    std::printf(
        "   %s  laps 2-3: RMS %7.3f mm, max %7.3f mm;  lap 1 (start from rest) max %7.3f "
        "mm;  RMS ratio motors/ideal %.1f\n",
        name(plant), 1e3 * f.rms, 1e3 * f.max, 1e3 * f.start_max, f.rms / ideal.rms);
  }
}

}  // namespace
}  // namespace diff_drive_nav

int main(int argc, char** argv)
{
  const diff_drive_nav::CsvOutput csv(argc, argv);
  std::ofstream goals_csv =
      csv.open("controller_goals", "mode,plant,run,position_error,heading_error,time");
  std::ofstream figure8_csv = csv.open("controller_figure8", "plant,t,ref_x,ref_y,x,y,error");
  diff_drive_nav::goalFigures(goals_csv);
  diff_drive_nav::trackingFigures(figure8_csv);
  std::ofstream turns_csv =
      csv.open("controller_turns", "angle,plant,optimum,turn_time,reached_time,heading_error");
  diff_drive_nav::turnFigures(turns_csv);
  diff_drive_nav::computeTime();
  std::ofstream ends_csv = csv.open("controller_trajectory_ends",
                                    "final_turn,plant,latency_cycles,end_gap,optimum,reached_after,"
                                    "wrong_way_rate,position_error,heading_error");
  diff_drive_nav::trajectoryEndFigures(ends_csv);
  std::ofstream starts_csv = csv.open(
      "controller_trajectory_starts",
      "start_turn,plant,latency_cycles,optimum,reached,max_deviation,max_lag,position_error");
  diff_drive_nav::trajectoryStartFigures(starts_csv);
  return 0;
}
