#include "security_policy.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <set>
#include <stdexcept>

#include "yaml_reader.hpp"

namespace autotrans::cli {

using runtime::ConfigError;

const SecurityGrant* SecurityPolicy::find(const std::string& identity) const {
  for (const auto& grant : grants)
    if (grant.identity == identity) return &grant;
  return nullptr;
}

namespace {

// Identity names become directory names and certificate CNs; topic patterns go into
// XML unescaped. Both are kept to characters that need no quoting anywhere.
bool valid_identity(const std::string& name) {
  return !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), [](char c) {
           return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
         });
}

bool valid_topic_pattern(const std::string& pattern) {
  return !pattern.empty() && pattern.size() <= 255 && std::all_of(pattern.begin(), pattern.end(), [](char c) {
           return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                  c == '/' || c == '*' || c == '?' || c == '-';
         });
}

std::vector<std::string> topics(const YamlReader& reader, const YAML::Node& node, const std::string& field) {
  if (!node) return {};
  std::vector<std::string> values = reader.list(node, field);
  for (size_t i = 0; i < values.size(); ++i)
    if (!valid_topic_pattern(values[i]))
      reader.fail(node[i], field, "'" + values[i] + "' is not a topic name or pattern (letters, digits, _ - / * ?)");
  return values;
}

void append_unique(std::vector<std::string>& to, const std::vector<std::string>& from) {
  for (const auto& item : from)
    if (std::find(to.begin(), to.end(), item) == to.end()) to.push_back(item);
}

std::string topic_list(const std::vector<std::string>& topics, const char* indent) {
  std::string out;
  for (const auto& topic : topics) out += std::string(indent) + "<topic>" + topic + "</topic>\n";
  return out;
}

}  // namespace

SecurityPolicy load_security_policy(const std::string& file) {
  const YAML::Node root = load_yaml_file(file, "security policy");
  YamlReader top(file, "");
  if (!root.IsMap()) top.fail(root, "", "expected a mapping");
  top.only_keys(root, {"domains", "protection", "stack_runtime", "identities"});
  SecurityPolicy policy;
  if (const YAML::Node protection = root["protection"]) {
    YamlReader reader(file, "protection");
    if (!protection.IsMap()) top.fail(protection, "protection", "expected a mapping of protection kinds");
    reader.only_keys(protection, {"discovery", "liveliness", "rtps", "metadata", "data"});
    const auto kind = [&](const char* key, std::string& to) {
      if (!protection[key]) return;
      to = reader.text(protection[key], key);
      if (to != "NONE" && to != "SIGN" && to != "ENCRYPT")
        reader.fail(protection[key], key, "'" + to + "' is not one of: NONE, SIGN, ENCRYPT");
    };
    kind("discovery", policy.protection.discovery);
    kind("liveliness", policy.protection.liveliness);
    kind("rtps", policy.protection.rtps);
    kind("metadata", policy.protection.metadata);
    kind("data", policy.protection.data);
  }
  if (const YAML::Node domains = root["domains"]) {
    YamlReader reader(file, "domains");
    if (!domains.IsMap()) top.fail(domains, "domains", "expected {min: N, max: N}");
    reader.only_keys(domains, {"min", "max"});
    if (domains["min"]) policy.domain_min = static_cast<int>(reader.number(domains["min"], "min", 0, 232));
    if (domains["max"]) policy.domain_max = static_cast<int>(reader.number(domains["max"], "max", 0, 232));
    if (policy.domain_min > policy.domain_max) top.fail(domains, "domains", "min is above max");
  }
  SecurityGrant stack_runtime;
  if (const YAML::Node runtime_node = root["stack_runtime"]) {
    YamlReader reader(file, "stack_runtime");
    reader.only_keys(runtime_node, {"publish", "subscribe"});
    stack_runtime.publish = topics(reader, runtime_node["publish"], "publish");
    stack_runtime.subscribe = topics(reader, runtime_node["subscribe"], "subscribe");
  }
  const YAML::Node identities = root["identities"];
  if (!identities || !identities.IsMap() || identities.size() == 0)
    top.fail(identities ? identities : root, "identities", "expected a mapping of identity names");
  for (const auto& item : identities) {
    const std::string name = item.first.as<std::string>();
    YamlReader reader(file, "identities." + name);
    if (!valid_identity(name))
      top.fail(item.first, "identities." + name, "an identity name is lower-case letters, digits, _ and - (at most 64)");
    if (!item.second.IsMap()) top.fail(item.second, "identities." + name, "expected publish: and subscribe: lists");
    reader.only_keys(item.second, {"publish", "subscribe", "stack_runtime"});
    SecurityGrant grant;
    grant.identity = name;
    grant.publish = topics(reader, item.second["publish"], "publish");
    grant.subscribe = topics(reader, item.second["subscribe"], "subscribe");
    const bool with_runtime = item.second["stack_runtime"] ? reader.boolean(item.second["stack_runtime"], "stack_runtime")
                                                           : true;
    if (with_runtime) {
      append_unique(grant.publish, stack_runtime.publish);
      append_unique(grant.subscribe, stack_runtime.subscribe);
    }
    policy.grants.push_back(std::move(grant));
  }
  return policy;
}

std::string security_subject(const std::string& identity) { return "CN=" + identity + ",O=autotrans"; }

bool topic_matches(const std::string& pattern, const std::string& topic) {
  return fnmatch(pattern.c_str(), topic.c_str(), 0) == 0;
}

std::string governance_xml(const SecurityPolicy& policy) {
  const SecurityProtection& p = policy.protection;
  // Element order follows the specification's XSD (Fast DDS's parser insists on it).
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<!-- autotrans domain governance (made by autotrans security governance; docs/security.md) -->\n"
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd\">\n"
         "  <domain_access_rules>\n"
         "    <domain_rule>\n"
         "      <domains>\n"
         "        <id_range><min>" + std::to_string(policy.domain_min) + "</min><max>" +
         std::to_string(policy.domain_max) + "</max></id_range>\n"
         "      </domains>\n"
         "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
         "      <enable_join_access_control>true</enable_join_access_control>\n"
         "      <discovery_protection_kind>" + p.discovery + "</discovery_protection_kind>\n"
         "      <liveliness_protection_kind>" + p.liveliness + "</liveliness_protection_kind>\n"
         "      <rtps_protection_kind>" + p.rtps + "</rtps_protection_kind>\n"
         "      <topic_access_rules>\n"
         "        <topic_rule>\n"
         "          <topic_expression>*</topic_expression>\n"
         "          <enable_discovery_protection>true</enable_discovery_protection>\n"
         "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
         "          <enable_read_access_control>true</enable_read_access_control>\n"
         "          <enable_write_access_control>true</enable_write_access_control>\n"
         "          <metadata_protection_kind>" + p.metadata + "</metadata_protection_kind>\n"
         "          <data_protection_kind>" + p.data + "</data_protection_kind>\n"
         "        </topic_rule>\n"
         "      </topic_access_rules>\n"
         "    </domain_rule>\n"
         "  </domain_access_rules>\n"
         "</dds>\n";
}

std::string permissions_xml(const SecurityPolicy& policy, const std::string& identity, const std::string& not_before,
                            const std::string& not_after) {
  const SecurityGrant* grant = policy.find(identity);
  if (!grant) throw std::invalid_argument("no identity '" + identity + "' in the security policy");
  std::string rule;
  if (!grant->publish.empty())
    rule += "          <publish>\n            <topics>\n" + topic_list(grant->publish, "              ") +
            "            </topics>\n          </publish>\n";
  if (!grant->subscribe.empty())
    rule += "          <subscribe>\n            <topics>\n" + topic_list(grant->subscribe, "              ") +
            "            </topics>\n          </subscribe>\n";
  const std::string domains = "          <domains>\n            <id_range><min>" + std::to_string(policy.domain_min) +
                              "</min><max>" + std::to_string(policy.domain_max) + "</max></id_range>\n          </domains>\n";
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<!-- permissions of identity '" + identity + "' (made by autotrans security permissions; docs/security.md) -->\n"
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd\">\n"
         "  <permissions>\n"
         "    <grant name=\"" + identity + "\">\n"
         "      <subject_name>" + security_subject(identity) + "</subject_name>\n"
         "      <validity>\n"
         "        <not_before>" + not_before + "</not_before>\n"
         "        <not_after>" + not_after + "</not_after>\n"
         "      </validity>\n" +
         (rule.empty() ? std::string() : "      <allow_rule>\n" + domains + rule + "      </allow_rule>\n") +
         "      <default>DENY</default>\n"
         "    </grant>\n"
         "  </permissions>\n"
         "</dds>\n";
}

}  // namespace autotrans::cli
