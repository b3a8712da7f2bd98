// DDS-Security documents from config/security.yaml (docs/security.md): the domain
// governance every participant shares and one permissions document per identity,
// both in the XML of the DDS-Security 1.1 specification (sections 9.4.1.2 and
// 9.4.1.3). scripts/security-setup signs them (S/MIME) with the project's CA.
#pragma once

#include <string>
#include <vector>

namespace autotrans::cli {

struct SecurityGrant {
  std::string identity;                // certificate CN, the directory under identities/
  std::vector<std::string> publish;    // DDS topic names or shell patterns ("*/state")
  std::vector<std::string> subscribe;
};

// What the governance protects and how (DDS-Security 1.1, 9.4.1.2.5): NONE, SIGN or
// ENCRYPT (SIGN authenticates, ENCRYPT also hides).
struct SecurityProtection {
  std::string discovery = "ENCRYPT";  // the endpoints' announcements (SEDP)
  std::string liveliness = "ENCRYPT";
  std::string rtps = "SIGN";          // whole RTPS messages, per receiver
  std::string metadata = "NONE";      // every submessage (data, heartbeat, gap, acknack) again, per receiver
  std::string data = "ENCRYPT";       // each sample's payload, once per writer
};

struct SecurityPolicy {
  int domain_min = 0, domain_max = 232;
  SecurityProtection protection;
  std::vector<SecurityGrant> grants;   // stack_runtime already merged in where it applies
  const SecurityGrant* find(const std::string& identity) const;
};

// Reads and validates the policy; a ConfigError names the file, line and field.
SecurityPolicy load_security_policy(const std::string& file);

// The certificate subject of an identity, as RFC 2253 prints it; permissions name it.
std::string security_subject(const std::string& identity);

// Governance: no unauthenticated participants, join access control, read and write
// access control on every topic, and the protection kinds of the policy.
std::string governance_xml(const SecurityPolicy& policy);

// Permissions of one identity, valid from not_before to not_after (UTC,
// "YYYY-MM-DDThh:mm:ss"); default DENY. Throws std::invalid_argument for an unknown
// identity.
std::string permissions_xml(const SecurityPolicy& policy, const std::string& identity, const std::string& not_before,
                            const std::string& not_after);

// True when a topic name matches a policy pattern the way Fast DDS's access control
// matches them (fnmatch, '*' crossing '/').
bool topic_matches(const std::string& pattern, const std::string& topic);

}  // namespace autotrans::cli
