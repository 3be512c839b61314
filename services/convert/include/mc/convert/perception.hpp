// Messages of the perception channels <-> mc_perception's types:
// depth_image_t (CAMERA_DEPTH), scene_t -> render primitives, surface_map_t (SURFACE_MAP),
// obstacle_map_t (OBSTACLE_MAP).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mc/depth_image_t.hpp"
#include "mc/obstacle_map_t.hpp"
#include "mc/perception/camera.hpp"
#include "mc/perception/depth_renderer.hpp"
#include "mc/perception/obstacle_grid.hpp"
#include "mc/perception/surface_map.hpp"
#include "mc/scene_t.hpp"
#include "mc/surface_map_t.hpp"

namespace mc::convert {

// The scene's shapes; a primitive's id is its shape's index.
std::vector<RenderPrimitive> to_primitives(const scene_t& m);

// Fills everything but utime, camera_name and camera_pose. zlib: compress the pixels.
void to_msg(const PinholeCamera& camera, const std::vector<uint16_t>& depth, double depth_unit, bool zlib,
            depth_image_t& out);

// The camera and pixels of a depth image; "" when fine, else what is wrong with it (sizes that
// do not match, a broken zlib stream, a camera that cannot be, ...).
std::string from_msg(const depth_image_t& m, PinholeCamera& camera, std::vector<uint16_t>& depth);

surface_map_t to_msg(const std::vector<MapSurface>& world_surfaces, int64_t utime);
// The map's support surfaces as the step planner reads them.
std::vector<MapSurface> from_msg(const surface_map_t& m);

obstacle_map_t to_msg(const ObstacleGrid& grid, int64_t utime);

}  // namespace mc::convert
