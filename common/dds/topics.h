#pragma once
// Which topic name and descriptor belong to each wire type.
#include "common.h"
#include "landmark.h"
#include "map.h"
#include "scan.h"
#include "status.h"
#include "stereo.h"
#include "task.h"

namespace comap::dds {

template <typename T>
struct TopicTraits;

#define COMAP_TOPIC(TYPE, NAME)                                                \
  template <>                                                                  \
  struct TopicTraits<TYPE> {                                                   \
    static const dds_topic_descriptor_t* descriptor() { return &TYPE##_desc; } \
    static constexpr const char* name = NAME;                                  \
  }

COMAP_TOPIC(comap_msg_Scan, "comap/scan");
COMAP_TOPIC(comap_msg_ScanAck, "comap/scan_ack");
COMAP_TOPIC(comap_msg_SlaveStatus, "comap/status");
COMAP_TOPIC(comap_msg_Task, "comap/task");
COMAP_TOPIC(comap_msg_Landmark, "comap/landmarks");
COMAP_TOPIC(comap_msg_MapRequest, "comap/map_request");
COMAP_TOPIC(comap_msg_MapReply, "comap/map_reply");
COMAP_TOPIC(comap_msg_StereoFrame, "comap/stereo");

#undef COMAP_TOPIC

}  // namespace comap::dds
