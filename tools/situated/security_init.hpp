#pragma once
// situated security init DIR: the files DDS Security needs (common/dds security.hpp), made
// with the openssl command: a certificate authority, one identity per service and tool, the
// domain's governance and each identity's permissions, both signed by the authority.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace situated::tools {

// An identity and what it may do: topics are DDS topic names or fnmatch patterns ("rt/*").
struct Grant {
  std::string name;  // also the certificate's CN and the directory under DIR/identities
  std::vector<std::string> publish, subscribe;
};

// Each of the seven services may publish and subscribe its own topics (and publish /health), in
// any namespace; the `situated` tool every topic; `observer` may only subscribe (a viewer that
// cannot steer the robot).
std::vector<Grant> default_grants();

struct SecurityInitOptions {
  std::filesystem::path dir;
  int days = 3650;       // validity of the certificates and permissions
  bool force = false;    // replace an existing DIR's files
};

// Governance: domains 0..max_domain, no unauthenticated participant, access control on join,
// read and write; discovery, liveliness, the RTPS messages, metadata and data encrypted.
std::string governance_xml(int max_domain);
// One identity's permissions document (valid from not_before to not_after, "YYYY-MM-DDThh:mm:ss"
// UTC), everything else denied.
std::string permissions_xml(const Grant& g, int max_domain, const std::string& not_before, const std::string& not_after);

int run_security_init(const SecurityInitOptions& o);
void add_security_command(CLI::App& app);

}  // namespace situated::tools
