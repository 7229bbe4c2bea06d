#pragma once
// A DDS domain participant.

#include <dds/dds.h>

#include <optional>

#include "situated/dds/security.hpp"

namespace situated::dds {

// Move-only owner of a DDS participant; the destructor deletes it (and with it every entity
// created under it).
//
// If the environment variable CYCLONEDDS_URI is unset or empty, the domain is first created
// in this process with loopback_config_xml() (dds_create_domain). The domain handle is shared
// by all Participants of that domain in the process (reference counted) and deleted with the
// last of them. If the domain already exists in this process for another reason, it is used
// as it is. With CYCLONEDDS_URI set, Cyclone configures the domain from it as usual.
//
// With a Security, the participant authenticates as that identity and encrypts what it sends
// (security.hpp). The one-argument form takes it from the environment (security_from_env():
// SITUATED_SECURITY), so every participant of a process is secured when that is set.
class Participant {
 public:
  explicit Participant(dds_domainid_t domain);
  Participant(dds_domainid_t domain, const std::optional<Security>& security);
  ~Participant();
  Participant(Participant&& other) noexcept;
  Participant& operator=(Participant&& other) noexcept;
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t handle() const { return participant_; }
  dds_domainid_t domain() const { return domain_; }

 private:
  void reset() noexcept;

  dds_domainid_t domain_ = 0;
  dds_entity_t participant_ = 0;
  bool holds_domain_ref_ = false;  // counted in the process-wide domain registry
};

}  // namespace situated::dds
