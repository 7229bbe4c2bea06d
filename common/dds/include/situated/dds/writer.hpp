#pragma once
// A typed DDS writer.

#include "situated/dds/endpoint.hpp"
#include "situated/dds/topic.hpp"

#include <string>

namespace situated::dds {

// Writes samples of the generated C type T (declared with SITUATED_DDS_TYPE) on a topic of
// its own. Move-only. A sample's sequences and strings may point into caller-owned memory
// (see situated/msgs/borrow.hpp): write() only serialises it.
template <class T>
class Writer : public detail::WriterBase {
 public:
  Writer(const Participant& participant, const std::string& dds_name, const QosProfile& profile)
      : detail::WriterBase(participant, TopicType<T>::descriptor(), dds_name, profile) {}

  void write(const T& sample) { write_raw(&sample); }  // throws DdsError

  // Inherited: uint32_t matched() const; bool wait_for_matched(n, timeout) const;
  //            dds_entity_t handle() const; const std::string& topic_name() const;
};

}  // namespace situated::dds
