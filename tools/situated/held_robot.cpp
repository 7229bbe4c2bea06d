#include "held_robot.hpp"

namespace situated::tools {

void write_gate(dds::Writer<msgs::DetectorGate>& out, bool enabled, uint32_t through, uint32_t goal_id) {
  msgs::DetectorGate m{};
  m.enabled = enabled;
  m.through_seq = through;
  m.goal_id = goal_id;
  out.write(m);
}

HeldRobot::~HeldRobot() { write_gate(out_, false, 0, 0); }

uint32_t HeldRobot::held() {
  obs_.pump_until(services_, [&] {
    const std::optional<uint32_t> at = waiting_at();
    return at && !obs_.inputs.empty() && obs_.inputs.back().seq >= *at && !obs_.sits.empty() &&
           obs_.sits.back().seq >= *at;
  });
  return *waiting_at();
}

std::optional<uint32_t> HeldRobot::waiting_at() const {
  if (truth_.events.empty() || truth_.events.rbegin()->first <= through_ || !truth_.events.rbegin()->second.pose)
    return std::nullopt;
  return truth_.events.rbegin()->first;
}

void HeldRobot::go_on(uint32_t events, uint32_t goal_id) {
  through_ = truth_.events.rbegin()->first + events - 1;
  write_gate(out_, true, through_, goal_id);
}

}  // namespace situated::tools
