#pragma once
// DDS Security (opt-in): the authentication, access-control and cryptographic plugins Debian's
// Cyclone DDS ships, configured per participant from a directory made by `situated security
// init DIR`:
//   DIR/ca.pem                       the certificate authority of identities and permissions
//   DIR/governance.p7s               the domain's rules, signed by the CA
//   DIR/identities/NAME/cert.pem     one identity per service and tool, signed by the CA
//   DIR/identities/NAME/key.pem
//   DIR/identities/NAME/permissions.p7s   what NAME may publish and subscribe, signed by the CA
// A participant with security talks only to participants authenticated by the same CA, and
// everything it sends is encrypted.
#include <dds/dds.h>

#include <filesystem>
#include <optional>
#include <string>

namespace situated::dds {

struct Security {
  std::filesystem::path dir;  // made by `situated security init`
  std::string identity;       // a directory under DIR/identities
};

// The environment's choice: SITUATED_SECURITY=DIR (unset or empty: no security), with
// `identity`, or SITUATED_SECURITY_IDENTITY when `identity` is empty (and "situated" when
// that is unset too).
std::optional<Security> security_from_env(const std::string& identity = "");

// The highest domain id Cyclone's access-control plugin accepts in governance and permissions.
inline constexpr dds_domainid_t kMaxSecureDomain = 230;

// Adds the plugins' properties for `s` to a participant QoS. Throws DdsError naming the file
// that is missing, or the domain if it is above kMaxSecureDomain.
void add_security(dds_qos_t* qos, const Security& s, dds_domainid_t domain);

}  // namespace situated::dds
