// Benchmark of the simulator and motor driver (measures, asserts nothing): the figures for the
// note.
//   1. Wheel-speed step response of the PI loop on the default motor model, with the loop
//      timing of the running system: physics at 400 Hz, encoder samples at 200 Hz, the driver's
//      PI at 100 Hz on the latest sample, its command held until the next control step.
//      Rise time (10-90 %), 2 % settling time, overshoot; also with 5 ms of extra latency.
//   2. Odometry drift against the truth over a 20 m drive with the default encoder model
//      (4096 ticks/rev, random-walk error 0.005 rad/sqrt(rad)), over many seeds.
// Run: bench_driver [--csv DIR]   (also driver_step.csv, the step responses against time, and
// driver_drift.csv, the odometry error every metre of every run; see bench_csv.h)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <vector>

#include "bench_csv.h"
#include "diff_drive_nav/core/angles.h"
#include "diff_drive_nav/core/dc_motor.h"
#include "diff_drive_nav/core/diff_drive_simulation.h"
#include "diff_drive_nav/core/pi_controller.h"
#include "diff_drive_nav/core/wheel_odometry.h"
#include "diff_drive_nav/core/wheel_speed_controller.h"

using namespace diff_drive_nav;

namespace
{
constexpr double kPhysicsDt = 1.0 / 400.0;  // config/simulator.yaml physics_rate
constexpr int kEncoderEvery = 2;            // wheel_state_rate 200 Hz
constexpr int kControlEvery = 4;            // motor_driver rate 100 Hz

struct StepFigures
{
  double rise = NAN;       ///< 10 % -> 90 % [s]
  double settling = NAN;   ///< last time outside +-2 % of the step [s]
  double overshoot = 0.0;  ///< peak beyond the set-point, % of the step
};

/// A wheel step with the latency as a delay of whole physics steps on the command.
/// Writes the speed at every physics step to trace (setpoint, latency [s], t [s], speed).
StepFigures wheelStepDelayed(double setpoint, int delay_steps, std::ostream& trace,
                             double duration = 1.0)
{
  const DcMotorParams motor;
  PiController pi{PiParams()};
  double speed = 0.0, sampled = 0.0, commanded = 0.0;
  std::deque<double> line(static_cast<std::size_t>(delay_steps + 1), 0.0);
  StepFigures figures;
  double t10 = NAN, t90 = NAN, peak = 0.0;
  const int steps = static_cast<int>(duration / kPhysicsDt);
  for (int k = 0; k < steps; ++k)
  {
    if (k % kEncoderEvery == 0)
      sampled = speed;
    if (k % kControlEvery == 0)
      commanded = pi.update(setpoint, sampled, kControlEvery * kPhysicsDt);
    line.push_back(commanded);  // what the driver outputs now reaches the motor delay_steps later
    const double voltage = line.front();
    line.pop_front();
    speed = stepMotor(motor, speed, voltage, kPhysicsDt).speed;
    const double t = (k + 1) * kPhysicsDt;
    trace << setpoint << ',' << delay_steps * kPhysicsDt << ',' << t << ',' << speed << '\n';
    if (std::isnan(t10) && speed >= 0.1 * setpoint)
      t10 = t;
    if (std::isnan(t90) && speed >= 0.9 * setpoint)
      t90 = t;
    peak = std::max(peak, speed);
    if (std::abs(speed - setpoint) > 0.02 * std::abs(setpoint))
      figures.settling = t;
  }
  figures.rise = t90 - t10;
  figures.overshoot = std::max(0.0, 100.0 * (peak - setpoint) / setpoint);
  return figures;
}

struct Drift
{
  double position = 0.0;  ///< |odometry - truth| of the final position, both from the start [m]
  double heading = 0.0;   ///< |odometry - truth| of the final heading [rad]
  double travel = 0.0;    ///< true distance driven [m]
};

/// Drives the closed loop (PI driver + simulated robot) with the twist until the true travel
/// reaches distance, then stops; compares the wheel odometry with the truth. Writes the position
/// error every metre of travel to trace (case, seed, travel [m], error [m]).
Drift drive(const Twist2D& twist, double distance, unsigned seed, const EncoderParams& encoder,
            std::ostream& trace, const char* name)
{
  SimulationParams params;
  params.encoder = encoder;
  params.seed = seed;
  DiffDriveSimulation robot(params, Pose2D());
  WheelSpeedController controller(params.robot, PiParams(), AccelerationLimits());
  WheelOdometry odometry(params.robot.geometry());
  odometry.update(robot.encoderPositions(), 0.0);
  double travel = 0.0;
  WheelSpeeds sampled;
  WheelVoltages voltages;
  Pose2D last = robot.pose();
  for (long k = 0; k < 10000000; ++k)
  {
    const bool stopping = travel >= distance;
    if (k % kEncoderEvery == 0)
    {
      sampled = robot.measuredWheelSpeeds();
      odometry.update(robot.encoderPositions(), kEncoderEvery * kPhysicsDt);
    }
    if (k % kControlEvery == 0)
      voltages =
          controller.update(stopping ? Twist2D() : twist, sampled, kControlEvery * kPhysicsDt);
    robot.stepMotors(voltages, kPhysicsDt);
    const double before = travel;
    travel += std::hypot(robot.pose().x - last.x, robot.pose().y - last.y);
    if (std::floor(travel) > std::floor(before))
      trace << '"' << name << "\"," << seed << ',' << travel << ','
            << std::hypot(odometry.pose().x - robot.pose().x, odometry.pose().y - robot.pose().y)
            << '\n';
    last = robot.pose();
    if (stopping && std::abs(robot.wheelSpeeds().right) < 1e-4 &&
        std::abs(robot.wheelSpeeds().left) < 1e-4 && k % kEncoderEvery == 1)
      break;
  }
  odometry.update(robot.encoderPositions(), kEncoderEvery * kPhysicsDt);
  Drift drift;
  drift.position =
      std::hypot(odometry.pose().x - robot.pose().x, odometry.pose().y - robot.pose().y);
  drift.heading = std::abs(angleDifference(odometry.pose().theta, robot.pose().theta));
  drift.travel = travel;
  return drift;
}

void printDrift(const char* name, const Twist2D& twist, const EncoderParams& encoder, int seeds,
                std::ostream& trace)
{
  std::vector<double> positions, headings;
  double travel = 0.0;
  for (int seed = 1; seed <= seeds; ++seed)
  {
    const Drift drift = drive(twist, 20.0, static_cast<unsigned>(seed), encoder, trace, name);
    positions.push_back(drift.position);
    headings.push_back(drift.heading);
    travel = drift.travel;
  }
  const auto rms = [](const std::vector<double>& values)
  {
    double sum = 0.0;
    for (const double v : values)
      sum += v * v;
    return std::sqrt(sum / values.size());
  };
  std::sort(positions.begin(), positions.end());
  std::printf(
      "  %-34s %3d runs, %.2f m: position error rms %.4f m (%.2f %%), median %.4f m, "
      "max %.4f m; heading error rms %.5f rad\n",
      name, seeds, travel, rms(positions), 100.0 * rms(positions) / travel,
      positions[positions.size() / 2], positions.back(), rms(headings));
}
}  // namespace

int main(int argc, char** argv)
{
  const CsvOutput csv(argc, argv);
  std::ofstream step_csv = csv.open("driver_step", "setpoint,latency,t,speed");
  std::ofstream drift_csv = csv.open("driver_drift", "case,seed,travel,position_error");
  const PiParams pi;
  const DcMotorParams motor;
  std::printf(
      "Wheel-speed step response (motor K = %.2f rad/s/V, tau = %.3f s, %.0f V; PI kp = "
      "%.4f V s/rad, ki = %.3f V/rad; PI 100 Hz, encoders 200 Hz, physics 400 Hz)\n",
      motor.gain, motor.time_constant, motor.max_voltage, pi.kp, pi.ki);
  const double tau_c = motor.time_constant / (motor.gain * pi.kp);
  std::printf(
      "  design: PI zero on the motor pole, closed loop 1 / (%.3f s + 1): rise %.3f s, "
      "2 %% settling %.3f s, no overshoot\n",
      tau_c, std::log(9.0) * tau_c, std::log(50.0) * tau_c);
  for (const int delay : {0, 2})
  {
    for (const double setpoint : {2.0, 5.0, 7.0, 10.0, 15.0})
    {
      const StepFigures f = wheelStepDelayed(setpoint, delay, step_csv);
      const bool saturates = pi.kp * setpoint > motor.max_voltage;
      std::printf(
          "  step 0 -> %4.1f rad/s (v %.2f m/s)%s, latency %.1f ms: rise %.3f s, "
          "settling (2 %%) %.3f s, overshoot %.2f %%\n",
          setpoint, 0.05 * setpoint, saturates ? " [saturates]" : "            ",
          delay * kPhysicsDt * 1e3, f.rise, f.settling, f.overshoot);
    }
  }

  std::printf("\nOdometry drift over 20 m against the truth (closed loop, encoders at 200 Hz)\n");
  const EncoderParams defaults;
  EncoderParams quantised_only = defaults;
  quantised_only.noise = 0.0;
  printDrift("straight, 0.4 m/s, default noise", {0.4, 0.0}, defaults, 50, drift_csv);
  printDrift("circle R 1 m, 0.4 m/s, default noise", {0.4, 0.4}, defaults, 50, drift_csv);
  printDrift("straight, 0.4 m/s, quantisation only", {0.4, 0.0}, quantised_only, 1, drift_csv);
  printDrift("circle R 1 m, quantisation only", {0.4, 0.4}, quantised_only, 1, drift_csv);
  return 0;
}
