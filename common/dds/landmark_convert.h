#pragma once
// IDL <-> core conversion for the feature map's entries (comap/landmarks). The wire carries
// the last observation's stamp only; the accumulated weight stays with the master.
#include "landmark.h"
#include "map/landmark.h"

namespace comap::dds {

comap_msg_Landmark to_wire(const map::LandmarkPatch& patch);
map::LandmarkPatch from_wire(const comap_msg_Landmark& msg);

}  // namespace comap::dds
