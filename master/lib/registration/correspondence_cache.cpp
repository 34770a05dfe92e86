#include "registration/correspondence_cache.h"

#include <cmath>

namespace comap::master::registration {

void CorrespondenceCache::reset(std::size_t points) {
  entries_.assign(points, Entry{Eigen::Vector3f::Zero(), -1, 0.0f, -1});
  searches_ = reused_ = 0;
}

std::int32_t CorrespondenceCache::nearest(const RegistrationTarget& target, std::size_t i,
                                          const Eigen::Vector3f& q, float max_distance,
                                          float margin, float* distance_squared) {
  Entry& e = entries_[i];
  const int level = target.level_for(max_distance);
  if (e.level == level) {
    const float delta = (q - e.query).norm();
    if (e.index >= 0) {
      const float d2 = (q - target.points()[e.index]).squaredNorm();
      const float slack = e.bound - delta;
      if (slack > 0.0f && d2 <= slack * slack) {
        ++reused_;
        *distance_squared = d2;
        return d2 <= max_distance * max_distance ? e.index : -1;
      }
    } else if (max_distance <= e.bound - delta) {
      ++reused_;
      *distance_squared = max_distance * max_distance;
      return -1;
    }
  }
  ++searches_;
  const NearestPair n = target.nearest_pair(q, max_distance, margin);
  e = Entry{q, n.index, std::sqrt(n.other_squared), level};
  *distance_squared = n.distance_squared;
  return n.index >= 0 && n.distance_squared <= max_distance * max_distance ? n.index : -1;
}

}  // namespace comap::master::registration
