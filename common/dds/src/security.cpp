#include "situated/dds/security.hpp"

#include "situated/dds/error.hpp"

#include <cstdlib>
#include <string>

namespace situated::dds {
namespace {

namespace fs = std::filesystem;

// Debian's libddsc finds its plugins in its own directory by these names.
constexpr const char* kAuthLibrary = "dds_security_auth";
constexpr const char* kAccessLibrary = "dds_security_ac";
constexpr const char* kCryptoLibrary = "dds_security_crypto";

std::string existing_file(const fs::path& p, const Security& s) {
  if (!fs::is_regular_file(p))
    throw DdsError("security: " + p.string() + " does not exist (identity '" + s.identity + "' of " + s.dir.string() +
                       "; made by `situated security init " + s.dir.string() + "`)",
                   DDS_RETCODE_BAD_PARAMETER);
  return "file:" + fs::absolute(p).string();
}

// One plugin: dds.sec.KIND.library.path, and its init_NAME and finalize_NAME entry points.
void add_plugin(dds_qos_t* qos, const std::string& kind, const char* library, const std::string& name) {
  const std::string key = "dds.sec." + kind + ".library.";
  dds_qset_prop(qos, (key + "path").c_str(), library);
  dds_qset_prop(qos, (key + "init").c_str(), ("init_" + name).c_str());
  dds_qset_prop(qos, (key + "finalize").c_str(), ("finalize_" + name).c_str());
}

}  // namespace

std::optional<Security> security_from_env(const std::string& identity) {
  const char* dir = std::getenv("SITUATED_SECURITY");
  if (dir == nullptr || *dir == '\0') return std::nullopt;
  std::string who = identity;
  if (who.empty()) {
    const char* env = std::getenv("SITUATED_SECURITY_IDENTITY");
    who = (env != nullptr && *env != '\0') ? env : "situated";
  }
  return Security{dir, who};
}

void add_security(dds_qos_t* qos, const Security& s, dds_domainid_t domain) {
  if (domain > kMaxSecureDomain)
    throw DdsError("security: DDS domain " + std::to_string(domain) + " cannot be secured: Cyclone's access control takes domains 0.." +
                       std::to_string(kMaxSecureDomain),
                   DDS_RETCODE_BAD_PARAMETER);
  const fs::path id = s.dir / "identities" / s.identity;
  const std::string ca = existing_file(s.dir / "ca.pem", s);
  const std::string governance = existing_file(s.dir / "governance.p7s", s);
  const std::string cert = existing_file(id / "cert.pem", s);
  const std::string key = existing_file(id / "key.pem", s);
  const std::string permissions = existing_file(id / "permissions.p7s", s);
  add_plugin(qos, "auth", kAuthLibrary, "authentication");
  add_plugin(qos, "crypto", kCryptoLibrary, "crypto");
  add_plugin(qos, "access", kAccessLibrary, "access_control");
  dds_qset_prop(qos, "dds.sec.auth.identity_ca", ca.c_str());
  dds_qset_prop(qos, "dds.sec.auth.identity_certificate", cert.c_str());
  dds_qset_prop(qos, "dds.sec.auth.private_key", key.c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions_ca", ca.c_str());
  dds_qset_prop(qos, "dds.sec.access.governance", governance.c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions", permissions.c_str());
}

}  // namespace situated::dds
