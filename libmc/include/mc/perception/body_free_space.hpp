// The robot's own body is free space (Sec. II): a support surface is the top of a solid (the
// planners' obstacles are the prisms below the surfaces), so no part of a surface can lie over
// a part of the robot that is below the surface's plane. Fused boundaries grow outwards at a
// tread's edges (the farthest point of each bin keeps the noisiest frame's), and a tread's
// nosing then reaches over the toe that stands in front of its riser: the robot, standing
// there, would be inside a solid.
#pragma once

#include <vector>

#include "mc/perception/depth_renderer.hpp"
#include "mc/perception/surface_map.hpp"

namespace mc {

struct BodyClipParams {
  // [m] a body part counts when its lowest point is this far under the plane: more than the
  // map's height error (a perceived map 1.6 degrees off tilted its treads by 23 mm at the robot,
  // and at 2 cm the sole standing on tread 1 cut tread 1 away), less than a 5 cm rise
  double below = 0.04;
  // [m] kept between a clipped boundary and the body's footprint: more than the clearance a
  // planner's stance keeps from what it does not stand on (contact_planner: 7.5 mm of its 1 cm),
  // so the stance the robot stands in is one the planner accepts
  double margin = 0.015;
};

// A surface whose boundary reaches over the footprint of a body primitive below its plane (the
// primitive's world bounding box in x, y, grown by the margin) is cut along one side of that
// footprint, the side that moves its boundary least: every boundary point beyond it moves onto
// it (on the surface's plane), so the surface ends there along its whole length, as the box the
// planners put under a surface does. Its area is updated. Returns the number of points moved.
int clip_surfaces_to_body(std::vector<MapSurface>& surfaces, const std::vector<RenderPrimitive>& body,
                          const BodyClipParams& params = {});

}  // namespace mc
