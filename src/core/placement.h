// Random placement of fibres (and spheres, see mix.h) without overlap, reproducible from the seed.
#pragma once

#include <vector>

#include "core/fibre_geometry.h"
#include "core/random.h"

namespace sfrscc::core {

struct FibrePose {
  Vec3 position_m;  // centre of mass
  Quat orientation;  // body to world (body x = shaft)
};

// Places `count` fibres at uniformly random positions and isotropic random orientations with
// every member sphere inside [lo, hi], no member closer than 2 r to a member of another fibre,
// and none inside an obstacle sphere (centre, exclusion radius: e.g. an element's core radius).
// Throws std::runtime_error naming the fibre that did not fit after `attempts_per_fibre` tries.
std::vector<FibrePose> place_fibres(int count, const FibreGeometry& g, const Vec3& lo_m, const Vec3& hi_m, Rng& rng,
                                    const std::vector<Vec3>& obstacle_centre_m = {},
                                    const std::vector<double>& obstacle_radius_m = {}, int attempts_per_fibre = 5000);

}  // namespace sfrscc::core
