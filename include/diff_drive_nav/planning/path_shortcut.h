/// \file
/// Deterministic shortcutting of a polyline path: every shortcut is accepted only when the given
/// segment check passes, so the result is as collision-free as the check.
#pragma once

#include <functional>
#include <vector>

#include "diff_drive_nav/planning/prm_planner.h"

namespace diff_drive_nav
{
/// True when the straight segment between two points is free.
using SegmentCheck = std::function<bool(const Point2D& from, const Point2D& to)>;

/// Greedy shortcut: from each kept point, jump to a far later point the check can see (the
/// goal when visible, else the farthest visible of the points 2, 4, 8, ... ahead, or a visible
/// one just before the first hidden of those). Endpoints are kept; the length never grows (each
/// jump replaces a sub-path by a chord). Checks grow about linearly with the path.
std::vector<Point2D> shortcutPath(const std::vector<Point2D>& path, const SegmentCheck& is_free);

/// Cheap first pass: from each kept point, walk on while the next point is still visible
/// (checks grow linearly with the path, where shortcutPath's grow quadratically). The length
/// never grows.
std::vector<Point2D> extendWhileVisible(const std::vector<Point2D>& path,
                                        const SegmentCheck& is_free);

/// extendWhileVisible and shortcutPath, then up to max_rounds times {cut every corner as far as the
/// check allows (by half of its segments, or a quarter, ...); shortcutPath}, until a round shortens
/// the path by less than relative_tolerance. Corner cuts let the path leave the roadmap's vertices
/// and pull it taut around obstacle corners, towards the shortest path in the homotopy class.
/// \param max_rounds          Rounds, >= 0 (0: one plain shortcutPath)
/// \param relative_tolerance  Stop when a round gains less than this fraction of the length
/// \param is_tight            Optional: true for an inner vertex (its neighbours given) that no
///                            corner cut can shorten by more than a negligible amount (a path
///                            taut around an exact obstacle corner); such vertices are kept
///                            without spending checks on them
std::vector<Point2D> simplifyPath(
    const std::vector<Point2D>& path, const SegmentCheck& is_free, int max_rounds,
    double relative_tolerance = 1e-3,
    const std::function<bool(const Point2D& previous, const Point2D& vertex, const Point2D& next)>&
        is_tight = nullptr);

/// Replaces each pair of inner vertices closer than min_spacing by the corner where the lines
/// of their outer segments meet (within min_spacing of both), when the two new segments pass
/// the check; repeated until no pair merges. Corner cutting leaves clusters of vertices a few
/// millimetres apart around rounded obstacle corners, which a spline through the waypoints
/// would turn into wiggles; the merged corner lies on the outer side, away from the obstacle.
/// Endpoints are kept.
/// \param min_spacing  Pairs closer than this merge [same unit as the path]
std::vector<Point2D> mergeCloseVertices(const std::vector<Point2D>& path, double min_spacing,
                                        const SegmentCheck& is_free);

/// Length of a polyline [m].
double polylineLength(const std::vector<Point2D>& path);

}  // namespace diff_drive_nav
