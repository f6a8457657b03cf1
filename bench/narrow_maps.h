/// \file
/// Seeded generator of narrow-passage maps for bench_planner --suite: mazes with corridors of a
/// given width (recursive backtracker on a coarse grid, walls one cell thick) and room maps
/// whose rooms are joined by doors of a given width, and random obstacle maps. The same seed gives
/// the same map.
#pragma once

#include <algorithm>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "diff_drive_nav/core/occupancy_grid.h"

namespace diff_drive_nav
{
/// A maze of cells x cells corridors `width` cells wide, walls 1 cell thick.
inline OccupancyGrid generateMaze(int cells, int width, double resolution, unsigned seed)
{
  const int pitch = width + 1;
  const int size = cells * pitch + 1;
  OccupancyGrid map(size, size, resolution, Pose2D{}, kOccupiedCell);
  const auto carve = [&](int col0, int row0, int cols, int rows)
  {
    for (int r = row0; r < row0 + rows; ++r)
      for (int c = col0; c < col0 + cols; ++c)
        map.set({c, r}, kFreeCell);
  };
  std::mt19937 random(seed);
  std::vector<char> visited(static_cast<std::size_t>(cells) * cells, 0);
  std::vector<std::pair<int, int>> stack{{0, 0}};
  visited[0] = 1;
  carve(1, 1, width, width);
  const int dc[4] = {1, -1, 0, 0}, dr[4] = {0, 0, 1, -1};
  while (!stack.empty())
  {
    const auto [c, r] = stack.back();
    std::vector<int> options;
    for (int k = 0; k < 4; ++k)
    {
      const int nc = c + dc[k], nr = r + dr[k];
      if (nc >= 0 && nr >= 0 && nc < cells && nr < cells && !visited[nr * cells + nc])
        options.push_back(k);
    }
    if (options.empty())
    {
      stack.pop_back();
      continue;
    }
    const int k = options[std::uniform_int_distribution<int>(0, options.size() - 1)(random)];
    const int nc = c + dc[k], nr = r + dr[k];
    visited[nr * cells + nc] = 1;
    carve(1 + nc * pitch, 1 + nr * pitch, width, width);
    // The wall between the two cells.
    carve(1 + std::min(c, nc) * pitch + (dc[k] != 0 ? width : 0),
          1 + std::min(r, nr) * pitch + (dr[k] != 0 ? width : 0), dc[k] != 0 ? 1 : width,
          dr[k] != 0 ? 1 : width);
    stack.push_back({nc, nr});
  }
  return map;
}

/// rooms x rooms square rooms of `room` cells inside walls 1 cell thick; every pair of
/// neighbouring rooms shares a door `door` cells wide at a random place of their wall, and each
/// room holds a few random boxes (furniture) away from the doors.
inline OccupancyGrid generateRooms(int rooms, int room, int door, double resolution, unsigned seed)
{
  const int pitch = room + 1;
  const int size = rooms * pitch + 1;
  OccupancyGrid map(size, size, resolution, Pose2D{}, kFreeCell);
  std::mt19937 random(seed);
  for (int i = 0; i < size; ++i)
    for (int k = 0; k <= rooms; ++k)
    {
      map.set({k * pitch, i}, kOccupiedCell);
      map.set({i, k * pitch}, kOccupiedCell);
    }
  std::uniform_int_distribution<int> place(1, room - door - 1);
  for (int r = 0; r < rooms; ++r)
    for (int c = 0; c < rooms; ++c)
    {
      if (c + 1 < rooms)  // door in the east wall
      {
        const int at = 1 + r * pitch + place(random);
        for (int i = 0; i < door; ++i)
          map.set({(c + 1) * pitch, at + i}, kFreeCell);
      }
      if (r + 1 < rooms)  // door in the north wall
      {
        const int at = 1 + c * pitch + place(random);
        for (int i = 0; i < door; ++i)
          map.set({at + i, (r + 1) * pitch}, kFreeCell);
      }
      // Two boxes of a fifth of the room, kept a door's width off the walls.
      std::uniform_int_distribution<int> corner(door + 2, room - room / 5 - door - 2);
      for (int box = 0; box < 2; ++box)
      {
        const int bc = 1 + c * pitch + corner(random), br = 1 + r * pitch + corner(random);
        for (int rr = br; rr < br + room / 5; ++rr)
          for (int cc = bc; cc < bc + room / 5; ++cc)
            map.set({cc, rr}, kOccupiedCell);
      }
    }
  return map;
}

/// size x size cells, each blocked with probability `fraction` (Moving AI's random maps).
inline OccupancyGrid generateRandomObstacles(int size, double fraction, double resolution,
                                             unsigned seed)
{
  OccupancyGrid map(size, size, resolution, Pose2D{}, kFreeCell);
  std::mt19937 random(seed);
  std::bernoulli_distribution blocked(fraction);
  for (int r = 0; r < size; ++r)
    for (int c = 0; c < size; ++c)
      if (blocked(random))
        map.set({c, r}, kOccupiedCell);
  return map;
}

}  // namespace diff_drive_nav
