/// \file
/// Unplanned obstacles: shapes that are not in /map (a person, a box left in a corridor). The
/// simulator puts them in the world (collisions and the laser see them); nothing else knows them.
/// ROS-free.
#pragma once

#include <string>
#include <vector>

#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// One obstacle: an upright cylinder (a disc in the plane) or a box, in the map frame.
struct Obstacle
{
  enum class Shape
  {
    kCircle,  ///< Disc of `radius` around `pose`
    kBox      ///< Rectangle of 2 half_length x 2 half_width, centred on `pose`, turned by its yaw
  };

  std::string id;  ///< Name; adding an obstacle with a known id replaces it
  Shape shape = Shape::kCircle;
  Pose2D pose;               ///< Centre [m] and yaw (boxes) [rad] in the map frame
  double radius = 0.1;       ///< Circle radius [m], > 0
  double half_length = 0.1;  ///< Box half extent along its own x [m], > 0
  double half_width = 0.1;   ///< Box half extent along its own y [m], > 0

  static Obstacle circle(const std::string& id, double x, double y, double radius);
  static Obstacle box(const std::string& id, const Pose2D& pose, double length, double width);

  /// Throws std::invalid_argument naming the obstacle and the size or pose that is invalid.
  void validate() const;
};

/// Distance from (x, y) along the direction `angle` to the obstacle's boundary [m]; 0 when the
/// ray starts inside it, +inf when it misses.
/// \param x, y   Ray origin in the map frame [m]
/// \param angle  Ray direction in the map frame [rad]
double rayDistance(const Obstacle& obstacle, double x, double y, double angle);

/// True when the closed disc of `radius` [m] around (x, y) [m] overlaps the obstacle.
bool discOverlaps(const Obstacle& obstacle, double x, double y, double radius);

/// The obstacles present, by id.
class ObstacleSet
{
public:
  /// Adds an obstacle, or replaces the one with the same id (a moved obstacle).
  /// \throws std::invalid_argument when obstacle.validate() does
  void add(const Obstacle& obstacle);
  /// Removes the obstacle with this id; false when there is none.
  bool remove(const std::string& id);
  void clear() { obstacles_.clear(); }

  const std::vector<Obstacle>& all() const { return obstacles_; }
  bool empty() const { return obstacles_.empty(); }

  /// The nearest rayDistance over all obstacles [m] (+inf for none).
  double rayDistance(double x, double y, double angle) const;
  /// True when the disc overlaps any obstacle.
  bool discOverlaps(double x, double y, double radius) const;

private:
  std::vector<Obstacle> obstacles_;
};

}  // namespace diff_drive_nav
