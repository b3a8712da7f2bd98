// The topics of the contract: the one table every tool and docs/contract.md use.
#pragma once

#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "autotrans/runtime/qos.hpp"
#include "autotrans_reflect.hpp"

namespace autotrans::runtime {

struct TopicInfo {
  std::string suffix;       // "state"; the DDS topic is "<vehicle>/state" when namespaced
  std::string type;         // short type name, "VehicleState"
  QosProfile qos;
  bool namespaced;          // false: one domain-wide topic ("health", "clock")
  std::string rate;         // nominal rate, for people
  std::string publishers;
  std::string readers;
};

const std::vector<TopicInfo>& contract_topics();

// "<vehicle>/<suffix>" for namespaced topics, the suffix itself otherwise.
std::string topic_name(const TopicInfo& topic, const std::string& vehicle);

// Finds a contract topic by full name ("uav1/state") or by suffix ("state", taken in
// default_vehicle). Returns nullptr when unknown; vehicle_out receives the vehicle.
const TopicInfo* find_topic(const std::string& name, const std::string& default_vehicle,
                            std::string* vehicle_out);

// The contract table in Markdown (what docs/contract.md holds).
std::string contract_markdown();

template <class T>
struct TypeTag {
  using type = T;
};

// Calls f(TypeTag<T>{}) for the message type whose short name is `name`;
// false when there is none.
template <class F>
bool with_message_type(std::string_view name, F&& f) {
  bool found = false;
  std::apply([&](auto... tags) {
    ((!found && name == reflect::TypeName<typename decltype(tags)::type>::short_name
          ? (f(tags), found = true)
          : false),
     ...);
  }, []<class... T>(std::tuple<T...>*) { return std::tuple<TypeTag<T>...>{}; }(
      static_cast<reflect::MessageTypes*>(nullptr)));
  return found;
}

}  // namespace autotrans::runtime
