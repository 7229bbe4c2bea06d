#pragma once
// Topics, and the mapping from a generated C type to its topic descriptor.

#include "situated/dds/qos.hpp"

#include <dds/dds.h>

#include <string>
#include <type_traits>

namespace situated::dds {

class Participant;

// Maps a generated C type to its descriptor. Specialise it with SITUATED_DDS_TYPE.
template <class T>
struct TopicType {
  static_assert(!std::is_same_v<T, T>,
                "no TopicType<T>: declare the type with SITUATED_DDS_TYPE(CTYPE, DESC) "
                "(situated/msgs/types.hpp does it for every type of idl/)");
};

// SITUATED_DDS_TYPE(CTYPE, DESC): TopicType<CTYPE>::descriptor() returns &DESC. Use it at global
// namespace scope, e.g. SITUATED_DDS_TYPE(sensor_msgs_msg_dds__LaserScan_,
//                                          sensor_msgs_msg_dds__LaserScan__desc)
#define SITUATED_DDS_TYPE(CTYPE, DESC)                                           \
  template <>                                                                    \
  struct situated::dds::TopicType<CTYPE> {                                       \
    static const dds_topic_descriptor_t* descriptor() { return &(DESC); }        \
  }

// A topic entity (move-only; the destructor deletes it). The QoS is set on the topic too.
// Cyclone shares one QoS among all topics of a name in a participant: if a topic of that
// name already exists in the participant with a different QoS, this topic uses the existing
// one's QoS (readers and writers always set their own QoS completely, so nothing is lost).
class Topic {
 public:
  Topic(const Participant& participant, const dds_topic_descriptor_t* descriptor,
        const std::string& dds_name, const QosProfile& profile);
  ~Topic();
  Topic(Topic&& other) noexcept;
  Topic& operator=(Topic&& other) noexcept;
  Topic(const Topic&) = delete;
  Topic& operator=(const Topic&) = delete;

  dds_entity_t handle() const { return topic_; }
  const std::string& name() const { return name_; }

 private:
  dds_entity_t topic_ = 0;
  std::string name_;
};

}  // namespace situated::dds
