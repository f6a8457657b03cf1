/// \file
/// Analytic reference trajectories (closed-form pose, v_r and omega_r) shared by the
/// controller's unit tests and its benchmark: ground truth without a spline in between.
#pragma once

#include <algorithm>
#include <cmath>

#include "diff_drive_nav/core/angles.h"
#include "diff_drive_nav/core/motion_controller.h"

namespace diff_drive_nav
{
/// A circle of radius R about (0, R) at constant speed, starting at the origin facing +x.
class CircleReference : public ReferenceTrajectory
{
public:
  CircleReference(double radius, double speed, double duration)
      : radius_(radius), speed_(speed), duration_(duration)
  {
  }
  double duration() const override { return duration_; }
  ReferenceState at(double t) const override
  {
    const double omega = speed_ / radius_;
    return {{radius_ * std::sin(omega * t), radius_ * (1.0 - std::cos(omega * t)),
             wrapAngle(omega * t)},
            speed_,
            omega};
  }

private:
  double radius_, speed_, duration_;
};

/// The figure-8 (Lissajous) x = A sin(w t), y = A/2 sin(2 w t); peak speed sqrt(2) A w at t = 0.
class FigureEightReference : public ReferenceTrajectory
{
public:
  FigureEightReference(double size, double peak_speed, double duration)
      : size_(size), rate_(peak_speed / (std::sqrt(2.0) * size)), duration_(duration)
  {
  }
  double duration() const override { return duration_; }
  /// Time of one full figure-8 [s].
  double period() const { return 2.0 * M_PI / rate_; }
  ReferenceState at(double t) const override
  {
    const double a = size_, w = rate_;
    const double x_dot = a * w * std::cos(w * t), y_dot = a * w * std::cos(2 * w * t);
    const double x_ddot = -a * w * w * std::sin(w * t);
    const double y_ddot = -2 * a * w * w * std::sin(2 * w * t);
    const double speed_squared = x_dot * x_dot + y_dot * y_dot;
    return {{a * std::sin(w * t), 0.5 * a * std::sin(2 * w * t), std::atan2(y_dot, x_dot)},
            std::sqrt(speed_squared),
            (x_dot * y_ddot - y_dot * x_ddot) / speed_squared};
  }

private:
  double size_, rate_, duration_;
};

/// A rest-to-rest straight line along +x: s(t) = L (3 tau^2 - 2 tau^3), tau = t / T.
class StraightReference : public ReferenceTrajectory
{
public:
  StraightReference(double length, double duration) : length_(length), duration_(duration) {}
  double duration() const override { return duration_; }
  ReferenceState at(double t) const override
  {
    const double tau = std::min(std::max(t / duration_, 0.0), 1.0);
    return {{length_ * (3 * tau * tau - 2 * tau * tau * tau), 0.0, 0.0},
            length_ * 6.0 * tau * (1.0 - tau) / duration_,
            0.0};
  }

private:
  double length_, duration_;
};

}  // namespace diff_drive_nav
