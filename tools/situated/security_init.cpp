#include "security_init.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "command.hpp"
#include "situated/dds/security.hpp"
#include "situated/launch/process.hpp"

namespace situated::tools {

namespace fs = std::filesystem;

namespace {

// What each service publishes and subscribes (ROS names; the topic map of ARCHITECTURE.md).
// Every service also publishes /health.
struct ServiceTopics {
  const char* name;
  std::vector<std::string> publish, subscribe;
};
const std::vector<ServiceTopics>& service_topics() {
  static const std::vector<ServiceTopics> table = {
      {"world_simulator", {"/scan", "/odom", "/ground_truth", "/collision"}, {"/cmd_motion", "/cmd_vel", "/obstacles"}},
      {"sensor_driver", {"/range_profile"}, {"/scan"}},
      {"branch_detector", {"/cmd_motion", "/cmd_vel", "/branch_event"}, {"/range_profile", "/odom", "/goal", "/plan", "/detector_gate"}},
      {"kohonen_encoder", {"/sensory_input", "/codebook"}, {"/branch_event"}},
      {"model_trainer", {"/model"}, {"/sensory_input", "/train_request"}},
      {"situator", {"/situation", "/lookahead_reply"}, {"/model", "/sensory_input", "/situator_command", "/lookahead_request"}},
      {"chaotic_planner", {"/plan"}, {"/model", "/situation", "/goal"}},
  };
  return table;
}

// The DDS topics of ROS names, with any namespace: "/scan" -> "rt/scan", "rt/*/scan".
std::vector<std::string> dds_topics(const std::vector<std::string>& ros_names) {
  std::vector<std::string> out;
  for (const std::string& n : ros_names) {
    out.push_back("rt" + n);
    out.push_back("rt/*" + n);
  }
  return out;
}

std::string find_openssl() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  for (std::string d; std::getline(dirs, d, ':');) {
    const fs::path p = fs::path(d.empty() ? "." : d) / "openssl";
    if (::access(p.c_str(), X_OK) == 0) return p.string();
  }
  throw std::runtime_error("security init: the openssl command is not on PATH (Debian: apt install openssl)");
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
  if (!out.flush()) throw std::runtime_error("security init: cannot write " + p.string());
}

// Runs openssl with `args`; throws with its output if it fails.
class OpenSsl {
 public:
  explicit OpenSsl(const fs::path& log) : program_(find_openssl()), log_(log) {}
  void operator()(const std::vector<std::string>& args) const {
    fs::remove(log_);  // the log holds this command's output only (Process appends)
    launch::Process p(launch::ProcessSpec{"openssl", program_, args, log_.string(), {}, false});
    const std::optional<int> rc = p.wait(std::chrono::seconds(60));
    if (rc && *rc == 0) return;
    std::string line = "openssl";
    for (const std::string& a : args) line += " " + a;
    throw std::runtime_error("security init: `" + line + "` " + (rc ? "exited " + std::to_string(*rc) : "timed out") +
                             ":\n" + read_text(log_));
  }

 private:
  std::string program_;
  fs::path log_;
};

std::string utc(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string topics_xml(const char* tag, const std::vector<std::string>& topics) {
  if (topics.empty()) return "";
  std::string s = std::string("        <") + tag + "><topics>\n";
  for (const std::string& t : topics) s += "          <topic>" + t + "</topic>\n";
  return s + "        </topics></" + tag + ">\n";
}

// A new EC key (prime256v1), readable by its owner only.
void new_key(const OpenSsl& openssl, const fs::path& key) {
  openssl({"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-out", key.string()});
  fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace);
}

void sign(const OpenSsl& openssl, const fs::path& dir, const fs::path& in, const fs::path& out) {
  // Cyclone reads clear-signed S/MIME of the text (-text).
  openssl({"smime", "-sign", "-text", "-in", in.string(), "-out", out.string(), "-signer", (dir / "ca.pem").string(), "-inkey",
           (dir / "private" / "ca_key.pem").string()});
}

}  // namespace

std::vector<Grant> default_grants() {
  std::vector<Grant> g;
  for (const ServiceTopics& s : service_topics()) {
    std::vector<std::string> publish = s.publish;
    publish.push_back("/health");
    g.push_back({s.name, dds_topics(publish), dds_topics(s.subscribe)});
  }
  g.push_back({"situated", {"*"}, {"*"}});
  g.push_back({"observer", {}, {"*"}});
  return g;
}

std::string governance_xml(int max_domain) {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>)" +
         std::to_string(max_domain) + R"(</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
}

std::string permissions_xml(const Grant& g, int max_domain, const std::string& not_before, const std::string& not_after) {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name=")" +
         g.name + R"(">
      <subject_name>CN=)" +
         g.name + R"(</subject_name>
      <validity><not_before>)" +
         not_before + "</not_before><not_after>" + not_after + R"(</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>)" +
         std::to_string(max_domain) + "</max></id_range></domains>\n" + topics_xml("publish", g.publish) +
         topics_xml("subscribe", g.subscribe) + R"(      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)";
}

int run_security_init(const SecurityInitOptions& o) {
  if (o.days < 1) throw std::invalid_argument("--days: must be >= 1");
  const fs::path dir = fs::absolute(o.dir);
  if (fs::exists(dir / "ca.pem") && !o.force)
    throw std::invalid_argument(dir.string() + " holds a certificate authority already (ca.pem); --force replaces it");
  fs::create_directories(dir / "private");
  fs::permissions(dir / "private", fs::perms::owner_all, fs::perm_options::replace);
  const OpenSsl openssl(dir / "private" / "openssl.log");
  const int max_domain = static_cast<int>(dds::kMaxSecureDomain);
  const std::string days = std::to_string(o.days);
  std::cout << "security init: a certificate authority in " << dir.string() << std::endl;
  new_key(openssl, dir / "private" / "ca_key.pem");
  openssl({"req", "-new", "-x509", "-sha256", "-days", days, "-subj", "/CN=situated CA", "-key",
           (dir / "private" / "ca_key.pem").string(), "-out", (dir / "ca.pem").string(), "-addext",
           "basicConstraints=critical,CA:TRUE", "-addext", "keyUsage=critical,keyCertSign,cRLSign,digitalSignature"});
  write_text(dir / "governance.xml", governance_xml(max_domain));
  sign(openssl, dir, dir / "governance.xml", dir / "governance.p7s");
  const fs::path leaf = dir / "private" / "leaf.cnf";
  write_text(leaf, "[leaf]\nbasicConstraints = CA:FALSE\nkeyUsage = critical, digitalSignature, keyAgreement\n");
  const std::time_t now = std::time(nullptr);
  const std::string not_before = utc(now - 24 * 3600), not_after = utc(now + static_cast<std::time_t>(o.days) * 24 * 3600);
  for (const Grant& g : default_grants()) {
    const fs::path id = dir / "identities" / g.name;
    fs::create_directories(id);
    new_key(openssl, id / "key.pem");
    openssl({"req", "-new", "-key", (id / "key.pem").string(), "-subj", "/CN=" + g.name, "-out", (id / "cert.csr").string()});
    openssl({"x509", "-req", "-sha256", "-days", days, "-in", (id / "cert.csr").string(), "-CA", (dir / "ca.pem").string(), "-CAkey",
             (dir / "private" / "ca_key.pem").string(), "-CAcreateserial", "-CAserial", (dir / "private" / "ca.srl").string(),
             "-extfile", leaf.string(), "-extensions", "leaf", "-out", (id / "cert.pem").string()});
    fs::remove(id / "cert.csr");
    write_text(id / "permissions.xml", permissions_xml(g, max_domain, not_before, not_after));
    sign(openssl, dir, id / "permissions.xml", id / "permissions.p7s");
    auto what = [](const std::vector<std::string>& topics) {
      return topics.empty() ? std::string("nothing") : topics[0] == "*" ? std::string("every topic")
                                                                           : std::to_string(topics.size() / 2) + " topics";
    };
    std::cout << "  identity " << g.name << ": publish " << what(g.publish) << ", subscribe " << what(g.subscribe) << std::endl;
  }
  std::cout << "security init: done. Use it with `--security " << dir.string() << "` or SITUATED_SECURITY=" << dir.string()
            << "; keep " << (dir / "private").string() << " to yourself" << std::endl;
  return 0;
}

void add_security_command(CLI::App& app) {
  CLI::App& group = add_group(app, "security", "DDS Security (opt-in): identities, governance and permissions");
  auto o = std::make_shared<SecurityInitOptions>();
  CLI::App* c = group.add_subcommand(
      "init", "make DIR: a certificate authority, one identity per service (its own topics only), `situated` (every "
              "topic) and `observer` (subscribe only), the signed governance (everything encrypted, no unauthenticated "
              "participant) and each identity's signed permissions");
  c->add_option("DIR", o->dir, "directory to make")->required();
  c->add_option("--days", o->days, "days the certificates and permissions are valid")->capture_default_str();
  c->add_flag("--force", o->force, "replace the files of a DIR made before");
  set_action(*c, [o] { return run_security_init(*o); });
}

}  // namespace situated::tools
