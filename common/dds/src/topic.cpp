#include "situated/dds/topic.hpp"

#include "situated/dds/error.hpp"
#include "situated/dds/participant.hpp"

#include <memory>
#include <utility>

namespace situated::dds {
namespace {

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};

// Cyclone 0.10 shares one QoS among the topics of a name in a participant and refuses a
// different one (DDS_RETCODE_INCONSISTENT_POLICY). Readers and writers set their QoS in full,
// so the topic-level QoS only matters as a default: reuse the existing topic's.
dds_entity_t create_with_existing_qos(dds_entity_t participant,
                                      const dds_topic_descriptor_t* descriptor,
                                      const std::string& name) {
  const dds_entity_t existing =
      check(dds_find_topic(DDS_FIND_SCOPE_PARTICIPANT, participant, name.c_str(), nullptr, 0),
            "dds_find_topic(" + name + ")");
  if (existing == 0) return DDS_RETCODE_INCONSISTENT_POLICY;  // vanished meanwhile
  std::unique_ptr<dds_qos_t, QosDeleter> qos(dds_create_qos());
  const dds_return_t rc = dds_get_qos(existing, qos.get());
  dds_delete(existing);
  check(rc, "dds_get_qos(topic " + name + ")");
  return dds_create_topic(participant, descriptor, name.c_str(), qos.get(), nullptr);
}

}  // namespace

Topic::Topic(const Participant& participant, const dds_topic_descriptor_t* descriptor,
             const std::string& dds_name, const QosProfile& profile)
    : name_(dds_name) {
  const Qos qos(profile);
  dds_entity_t topic =
      dds_create_topic(participant.handle(), descriptor, dds_name.c_str(), qos.get(), nullptr);
  if (topic == DDS_RETCODE_INCONSISTENT_POLICY) {
    topic = create_with_existing_qos(participant.handle(), descriptor, dds_name);
  }
  topic_ = check(topic, "dds_create_topic(" + dds_name + ", " + descriptor->m_typename + ")");
}

Topic::~Topic() {
  if (topic_ > 0) dds_delete(topic_);
}

Topic::Topic(Topic&& other) noexcept
    : topic_(std::exchange(other.topic_, 0)), name_(std::move(other.name_)) {}

Topic& Topic::operator=(Topic&& other) noexcept {
  if (this != &other) {
    if (topic_ > 0) dds_delete(topic_);
    topic_ = std::exchange(other.topic_, 0);
    name_ = std::move(other.name_);
  }
  return *this;
}

}  // namespace situated::dds
