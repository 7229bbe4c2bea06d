#include "situated/dds/participant.hpp"

#include "situated/dds/config.hpp"
#include "situated/dds/error.hpp"
#include "situated/dds/security.hpp"

#include <cstdlib>
#include <map>
#include <mutex>
#include <string>
#include <utility>

namespace situated::dds {
namespace {

// The domains this process created with the loopback configuration, with the number of
// Participants using each. The last Participant of a domain deletes it.
struct DomainRegistry {
  struct Entry {
    dds_entity_t handle = 0;  // 0: the domain existed already, not ours to delete
    int users = 0;
  };
  std::mutex mutex;
  std::map<dds_domainid_t, Entry> domains;
};

DomainRegistry& registry() {
  static DomainRegistry* instance = new DomainRegistry;  // never destroyed: usable at exit
  return *instance;
}

bool use_loopback_config() {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  return uri == nullptr || *uri == '\0';
}

void acquire_domain(dds_domainid_t domain) {
  // Cyclone itself would fail later, with "resulting port numbers ... are out of range".
  if (domain > kMaxLoopbackDomain)
    throw DdsError("DDS domain " + std::to_string(domain) + " is out of range: the loopback config's ports fit domains 0.." +
                       std::to_string(kMaxLoopbackDomain),
                   DDS_RETCODE_BAD_PARAMETER);
  DomainRegistry& reg = registry();
  std::lock_guard lock(reg.mutex);
  DomainRegistry::Entry& entry = reg.domains[domain];
  if (entry.users == 0) {
    const std::string xml = loopback_config_xml();
    const dds_entity_t handle = dds_create_domain(domain, xml.c_str());
    if (handle == DDS_RETCODE_PRECONDITION_NOT_MET) {
      entry.handle = 0;  // created elsewhere in this process: use it as it is
    } else {
      try {
        check(handle, "dds_create_domain(" + std::to_string(domain) + ", loopback config)");
      } catch (...) {
        reg.domains.erase(domain);
        throw;
      }
      entry.handle = handle;
    }
  }
  ++entry.users;
}

void release_domain(dds_domainid_t domain) noexcept {
  DomainRegistry& reg = registry();
  std::lock_guard lock(reg.mutex);
  auto it = reg.domains.find(domain);
  if (it == reg.domains.end()) return;
  if (--it->second.users == 0) {
    if (it->second.handle > 0) dds_delete(it->second.handle);
    reg.domains.erase(it);
  }
}

}  // namespace

Participant::Participant(dds_domainid_t domain) : Participant(domain, security_from_env()) {}

Participant::Participant(dds_domainid_t domain, const std::optional<Security>& security) : domain_(domain) {
  // The security properties first: a missing file is named before any domain is made.
  dds_qos_t* qos = nullptr;
  if (security) {
    qos = dds_create_qos();
    try {
      add_security(qos, *security, domain);
    } catch (...) {
      dds_delete_qos(qos);
      throw;
    }
  }
  if (use_loopback_config()) {
    try {
      acquire_domain(domain);
    } catch (...) {
      if (qos != nullptr) dds_delete_qos(qos);
      throw;
    }
    holds_domain_ref_ = true;
  }
  const dds_entity_t pp = dds_create_participant(domain, qos, nullptr);
  if (qos != nullptr) dds_delete_qos(qos);
  if (pp < 0) {
    if (holds_domain_ref_) release_domain(domain);
    holds_domain_ref_ = false;
    std::string what = "dds_create_participant(" + std::to_string(domain) + ")";
    if (security)
      what += " with DDS Security (identity '" + security->identity + "' of " + security->dir.string() +
              "; Cyclone's reason is on stderr)";
    if (const char* uri = std::getenv("CYCLONEDDS_URI"); uri != nullptr && *uri != '\0') {
      // Cyclone's own line (above, on stderr) says what is wrong with it; this names where.
      const std::string text(uri);
      what += " with the configuration of CYCLONEDDS_URI='" + (text.size() > 200 ? text.substr(0, 200) + "...'" : text + "'") +
              " (unset it for the project's loopback configuration)";
    }
    check(pp, what);
  }
  participant_ = pp;
}

Participant::~Participant() { reset(); }

Participant::Participant(Participant&& other) noexcept
    : domain_(other.domain_),
      participant_(std::exchange(other.participant_, 0)),
      holds_domain_ref_(std::exchange(other.holds_domain_ref_, false)) {}

Participant& Participant::operator=(Participant&& other) noexcept {
  if (this != &other) {
    reset();
    domain_ = other.domain_;
    participant_ = std::exchange(other.participant_, 0);
    holds_domain_ref_ = std::exchange(other.holds_domain_ref_, false);
  }
  return *this;
}

void Participant::reset() noexcept {
  if (participant_ > 0) dds_delete(participant_);
  participant_ = 0;
  if (holds_domain_ref_) release_domain(domain_);
  holds_domain_ref_ = false;
}

}  // namespace situated::dds
