#include "situated/msgs/topics.hpp"

namespace situated::msgs::topics {

dds::QosProfile profile(QosClass qos_class, int32_t depth, bool lockstep) {
  switch (qos_class) {
    case QosClass::Sensor: return dds::QosProfile::sensor(lockstep);
    case QosClass::Event: return dds::QosProfile::event();
    case QosClass::Latched: return dds::QosProfile::latched(depth);
  }
  return {};
}

UnknownTopic::UnknownTopic(std::string_view ros_name)
    : std::invalid_argument("unknown topic '" + std::string(ros_name) +
                            "'; known topics: " + known_names()) {}

std::string canonical_name(std::string_view ros_name) {
  std::string out;
  while (!ros_name.empty()) {
    const size_t slash = ros_name.find('/');
    const std::string_view segment = ros_name.substr(0, slash);
    if (!segment.empty()) {
      out += '/';
      out += segment;
    }
    if (slash == std::string_view::npos) break;
    ros_name.remove_prefix(slash + 1);
  }
  return out;
}

const std::vector<Info>& all() {
  static const std::vector<Info> infos = [] {
    std::vector<Info> v;
    for_each([&v](const auto& spec) {
      using T = typename std::remove_cvref_t<decltype(spec)>::type;
      const dds_topic_descriptor_t* descriptor = dds::TopicType<T>::descriptor();
      v.push_back(Info{spec.name, descriptor->m_typename, descriptor, spec.qos_class, spec.depth});
    });
    return v;
  }();
  return infos;
}

std::optional<Info> find(std::string_view ros_name) {
  const std::string name = canonical_name(ros_name);
  for (const Info& info : all()) {
    if (info.name == name) return info;
  }
  return std::nullopt;
}

const Info& get(std::string_view ros_name) {
  const std::string name = canonical_name(ros_name);
  for (const Info& info : all()) {
    if (info.name == name) return info;
  }
  throw UnknownTopic(ros_name);
}

std::string known_names() {
  std::string out;
  for (const Info& info : all()) {
    if (!out.empty()) out += ", ";
    out += info.name;
  }
  return out;
}

dds::QosProfile qos(std::string_view ros_name, bool lockstep) { return get(ros_name).qos(lockstep); }

void check_type(const Info& info, const dds_topic_descriptor_t* descriptor) {
  if (info.descriptor != descriptor) {
    throw std::invalid_argument("topic " + std::string(info.name) + " carries " +
                                std::string(info.type_name) + ", not " + descriptor->m_typename);
  }
}

}  // namespace situated::msgs::topics
