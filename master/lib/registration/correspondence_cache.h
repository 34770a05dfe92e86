#pragma once
// Skips the nearest-neighbour search of a source point whose answer cannot have changed since
// it was last searched: the Gauss-Newton steps of registration (registration/
// point_to_plane_icp.h) move most points by far less than the gap between their nearest and
// second-nearest target points once the pose is close, so most late iterations search almost
// nothing, and the answers are those a fresh search would give.
//
// Per source point it keeps the query q_s of its last search, the nearest point m found within
// the search limit L = min(D_max + margin, cell) and the bound b: no other target point of
// that level lies closer than b to q_s (the second nearest's distance, or L; RegistrationTarget
// ::nearest_pair). For the new query q, delta = |q - q_s|, the triangle inequality gives every
// other point a distance >= b - delta from q, so
//  - with m: d = |q - m| <= b - delta  ->  m is still the nearest (a match when d <= D_max,
//    else nothing lies within D_max);
//  - without m: D_max <= b - delta     ->  still nothing within D_max;
// otherwise (or when D_max moved the search to the other level) q is searched again. The
// margin is what lets a point without a match stay skipped while it moves: D_max only shrinks.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "registration/registration_target.h"

namespace comap::master::registration {

class CorrespondenceCache {
 public:
  // Forgets everything; room for `points` source points.
  void reset(std::size_t points);

  // What target.nearest(q, max_distance, distance_squared) gives for source point `i` at
  // query q (ties between equidistant points aside); searches with margin `margin` when the
  // cached answer cannot be proven.
  std::int32_t nearest(const RegistrationTarget& target, std::size_t i, const Eigen::Vector3f& q,
                       float max_distance, float margin, float* distance_squared);

  std::size_t searches() const { return searches_; }
  std::size_t reused() const { return reused_; }

 private:
  struct Entry {
    Eigen::Vector3f query;
    std::int32_t index;
    float bound;         // b, metres
    std::int32_t level;  // -1: never searched
  };
  std::vector<Entry> entries_;
  std::size_t searches_ = 0, reused_ = 0;
};

}  // namespace comap::master::registration
