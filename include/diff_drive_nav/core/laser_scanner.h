/// \file
/// A simulated planar laser scanner: rays cast against the occupied cells of a grid and the
/// unplanned obstacles, with range limits and Gaussian range noise. ROS-free: the simulator
/// node turns a scan into sensor_msgs/LaserScan.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "diff_drive_nav/core/obstacles.h"
#include "diff_drive_nav/core/occupancy_grid.h"
#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// The scanner's parameters (config/simulator.yaml, prefix laser_). Beams are spread evenly over
/// the field of view, centred on the laser's x axis.
struct LaserScanParams
{
  double fov = 6.283185307179586;  ///< Field of view [rad], in (0, 2 pi]
  int num_beams = 360;             ///< Beams per scan, >= 2
  double range_min = 0.05;         ///< Nearer returns are reported as range_min [m], >= 0
  double range_max = 6.0;          ///< No return beyond this: +inf (REP 117) [m], > range_min
  double range_noise = 0.005;      ///< Std. dev. of the Gaussian range error [m], >= 0
  double rate = 10.0;              ///< Scans per second [Hz], > 0

  /// Direction of the first beam relative to the laser's x axis [rad].
  double angleMin() const;
  /// Angle between neighbouring beams [rad]: a full circle does not repeat its first beam.
  double angleIncrement() const;
  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  void validate() const;
};

/// Distance from (x, y) along `angle` to the boundary of the first cell whose value is
/// >= occupied_threshold [m]: 0 when (x, y) is in one, +inf when none is within max_range.
/// Cells are walked in the order the ray enters them (Amanatides-Woo); the area off the grid and
/// unknown cells are free, as for discHitsObstacle.
/// \param x, y       Ray origin in the map frame [m]
/// \param angle      Ray direction in the map frame [rad]
/// \param max_range  Length of the ray [m], >= 0 (+inf: up to the grid's far corner)
double castRay(const OccupancyGrid& grid, std::int8_t occupied_threshold, double x, double y,
               double angle, double max_range);

/// The scanner. Not thread-safe (its noise generator).
class LaserScanner
{
public:
  /// \throws std::invalid_argument when params.validate() does
  LaserScanner(const LaserScanParams& params, unsigned seed);

  const LaserScanParams& params() const { return params_; }

  /// One scan from the laser's pose: ranges [m] in beam order (angleMin() upwards), the nearest
  /// of the map (if any) and the obstacles, plus noise, limited to [range_min, range_max];
  /// +inf where nothing is within range_max.
  /// \param laser  Pose of the laser frame in the map frame [m, rad]
  /// \param map    The static map, or nullptr for none
  std::vector<float> scan(const Pose2D& laser, const OccupancyGrid* map,
                          std::int8_t occupied_threshold, const ObstacleSet& obstacles);

private:
  LaserScanParams params_;
  std::mt19937 random_;
  std::normal_distribution<double> gaussian_{0.0, 1.0};
};

}  // namespace diff_drive_nav
