// Every contract topic's type has a recording schema that stands alone: no preprocessor
// line, and every type a field names is defined in the same text.
#include <gtest/gtest.h>

#include <regex>
#include <set>
#include <string>

#include "autotrans/runtime/contract.hpp"
#include "autotrans_contract_schemas.hpp"

namespace autotrans::recording {
namespace {

const std::set<std::string> kPrimitives = {"double", "float",  "boolean", "octet", "long",  "short",
                                           "char",   "string", "unsigned", "sequence", "wchar", "wstring"};

TEST(ContractSchemas, EveryContractTopicTypeHasOne) {
  std::set<std::string> types;
  for (const auto& topic : runtime::contract_topics()) types.insert(topic.type);
  EXPECT_EQ(types.size(), 17u);  // VehicleState, MotionCapture, ImuSample, ..., TrackingStatus, Heartbeat
  for (const auto& type : types) {
    const ContractSchema* schema = find_contract_schema("autotrans::msg::" + type);
    ASSERT_NE(schema, nullptr) << type;
    EXPECT_NE(schema->idl.find("struct " + type + " {"), std::string_view::npos) << type;
  }
  EXPECT_EQ(find_contract_schema("autotrans::msg::NoSuchType"), nullptr);
}

TEST(ContractSchemas, EachIsSelfContained) {
  int fields_checked = 0;
  for (const auto& schema : kContractSchemas) {
    const std::string text(schema.idl);
    EXPECT_EQ(text.find("#"), std::string::npos) << schema.type << " has a preprocessor line";
    std::set<std::string> defined;
    const std::regex definition(R"((?:struct|enum)\s+(\w+)\s*\{)");
    for (std::sregex_iterator it(text.begin(), text.end(), definition), end; it != end; ++it)
      defined.insert((*it)[1]);
    // A field: "    TypeName name;" or "    sequence<TypeName> name;" (comments removed first).
    const std::regex comment(R"(//[^\n]*)");
    const std::string code = std::regex_replace(text, comment, "");
    const std::regex field(R"(\n\s*(?:sequence<\s*)?([A-Za-z_]\w*)[^;\n{}]*;)");
    for (std::sregex_iterator it(code.begin(), code.end(), field), end; it != end; ++it) {
      const std::string type = (*it)[1];
      if (kPrimitives.count(type)) continue;
      ++fields_checked;
      EXPECT_TRUE(defined.count(type)) << schema.type << ": field type " << type << " is not defined in its schema";
    }
  }
  EXPECT_GT(fields_checked, 40);  // the struct-typed fields (header, vectors, ...) were seen
}

}  // namespace
}  // namespace autotrans::recording
