/// \file
/// The simulated wheel encoder: counts the wheel angle with a random error that grows with the
/// distance turned (slip and miscounts, so odometry drifts as on a real robot), and reports it
/// quantised to whole ticks.
#pragma once

#include <cstdint>
#include <random>

namespace diff_drive_nav
{
/// Encoder resolution and error model.
struct EncoderParams
{
  int ticks_per_revolution = 4096;  ///< Ticks per wheel revolution, >= 0; 0 = no quantisation
  /// Random-walk error of the counted angle [rad per sqrt(rad)], >= 0: each increment dphi gets a
  /// Gaussian error of standard deviation noise * sqrt(|dphi|), so after turning phi the count is
  /// off by about noise * sqrt(phi).
  double noise = 0.005;

  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  void validate() const;
};

/// One wheel's encoder.
class WheelEncoder
{
public:
  explicit WheelEncoder(const EncoderParams& params = EncoderParams());

  /// The wheel turned by increment [rad]; the counted angle follows with its random error.
  void advance(double increment, std::mt19937& random);

  /// Measured wheel angle [rad]: the counted angle, quantised to whole ticks (floor).
  double position() const;

  /// Whole ticks counted (floor of the counted angle in ticks); 0 without quantisation.
  std::int64_t ticks() const;

  /// The counted angle before quantisation [rad].
  double countedAngle() const { return counted_; }

private:
  EncoderParams params_;
  double counted_ = 0.0;
  std::normal_distribution<double> gaussian_{0.0, 1.0};
};

}  // namespace diff_drive_nav
