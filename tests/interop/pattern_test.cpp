// Offline checks of sample_pattern.hpp, without any network: the fill/dump pattern is
// what the interop test trusts, so it must give the same dump for the same seed in
// both type families, cover every length class, and notice a changed field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>

#include "autotrans_cyclone_reflect.hpp"
#include "autotrans_reflect.hpp"
#include "interop_protocol.hpp"
#include "sample_pattern.hpp"

namespace {

namespace ai = autotrans::interop;
namespace cr = autotrans::cyclone_reflect;
namespace fr = autotrans::reflect;

struct FastReflect {
    template <class T> static constexpr bool is_struct = fr::IsStruct<T>::value;
    template <class T> static constexpr bool is_enum = fr::IsEnum<T>::value;
    template <class T, class V> static void visit(T& m, V&& v) { fr::visit_fields(m, std::forward<V>(v)); }
    template <class E> static int enum_count(E e) { return fr::enum_count(e); }
    template <class E> static const char* const* enum_names(E e) { return fr::enum_names(e); }
};

struct CycloneReflect {
    template <class T> static constexpr bool is_struct = cr::IsStruct<T>::value;
    template <class T> static constexpr bool is_enum = cr::IsEnum<T>::value;
    template <class T, class V> static void visit(T& m, V&& v) { cr::visit_fields(m, std::forward<V>(v)); }
    template <class E> static int enum_count(E e) { return cr::enum_count(e); }
    template <class E> static const char* const* enum_names(E e) { return cr::enum_names(e); }
    static void* alloc(std::size_t bytes) { return dds_alloc(bytes); }
};

using DumpOf = std::function<std::string(uint64_t seed)>;

template <class... Ts> std::map<std::string, DumpOf> fast_dumpers(std::tuple<Ts...>*) {
    std::map<std::string, DumpOf> out;
    ((out[fr::TypeName<Ts>::short_name] =
          [](uint64_t seed) {
              Ts m;
              ai::fill<FastReflect>(m, seed);
              return ai::dump<FastReflect>(m);
          }),
     ...);
    return out;
}

template <class... Ts> std::map<std::string, DumpOf> cyclone_dumpers(std::tuple<Ts...>*) {
    std::map<std::string, DumpOf> out;
    ((out[cr::TypeName<Ts>::short_name] =
          [](uint64_t seed) {
              Ts m{};
              ai::fill<CycloneReflect>(m, seed);
              std::string d = ai::dump<CycloneReflect>(m);
              dds_sample_free(&m, cr::DescriptorOf<Ts>::get(), DDS_FREE_CONTENTS);
              return d;
          }),
     ...);
    return out;
}

const std::map<std::string, DumpOf>& fast() {
    static const auto m = fast_dumpers(static_cast<fr::MessageTypes*>(nullptr));
    return m;
}
const std::map<std::string, DumpOf>& cyclone() {
    static const auto m = cyclone_dumpers(static_cast<cr::MessageTypes*>(nullptr));
    return m;
}

// "path = value" lines of a dump as (path, value) pairs.
std::vector<std::pair<std::string, std::string>> lines(const std::string& dump) {
    std::vector<std::pair<std::string, std::string>> out;
    std::istringstream in(dump);
    std::string line;
    while (std::getline(in, line)) {
        const auto eq = line.find(" = ");
        out.emplace_back(line.substr(0, eq), eq == std::string::npos ? "" : line.substr(eq + 3));
    }
    return out;
}

TEST(InteropPattern, SameMessageTypesInBothFamilies) {
    std::set<std::string> f, c;
    for (const auto& [name, unused] : fast()) f.insert(name);
    for (const auto& [name, unused] : cyclone()) c.insert(name);
    EXPECT_EQ(f, c);
    EXPECT_GE(f.size(), 10U);
}

TEST(InteropPattern, BothFamiliesDumpTheSameForTheSameSeed) {
    for (const auto& [name, fast_dump] : fast()) {
        ASSERT_TRUE(cyclone().count(name)) << name;
        for (auto dir : {ai::Direction::ToCyclone, ai::Direction::FromCyclone}) {
            for (int k = 0; k < ai::kSamplesPerExchange; ++k) {
                const uint64_t seed = ai::sample_seed(name, dir, k);
                const std::string a = fast_dump(seed);
                const std::string b = cyclone().at(name)(seed);
                EXPECT_FALSE(ai::first_difference(a, b).has_value())
                    << name << " seed " << seed << ": " << ai::first_difference(a, b).value_or("");
                EXPECT_EQ(a, fast_dump(seed)) << name << ": fill is not deterministic";
            }
        }
    }
}

TEST(InteropPattern, DifferentSeedsDifferEverywhere) {
    // Every value outside sequences changes with the seed: no field is left constant.
    for (const auto& [name, dump_of] : fast()) {
        std::map<std::string, std::string> a, b;
        for (const auto& [path, value] : lines(dump_of(1000))) {
            if (path.find('[') == std::string::npos) a[path] = value;
        }
        for (const auto& [path, value] : lines(dump_of(1003))) {  // same length classes as 1000
            if (path.find('[') == std::string::npos) b[path] = value;
        }
        ASSERT_EQ(a.size(), b.size()) << name;
        for (const auto& [path, value] : a) {
            ASSERT_TRUE(b.count(path)) << name << " " << path;
            if (path.ends_with(".length") || value.starts_with("\"\" ")) continue;
            // Booleans and enums may repeat; everything else must not.
            if (value == "true" || value == "false" || value.find(" (") == 1) continue;
            EXPECT_NE(value, b.at(path)) << name << " " << path;
        }
    }
}

TEST(InteropPattern, ConsecutiveSeedsCoverEveryLengthClass) {
    for (const auto& [name, dump_of] : fast()) {
        // Top-level strings and sequences (no '[' in the path): over the samples of
        // one exchange each one is empty once and has more than one element once.
        std::map<std::string, std::set<std::string>> seen;
        for (int k = 0; k < ai::kSamplesPerExchange; ++k) {
            for (const auto& [path, value] : lines(dump_of(ai::sample_seed(name, ai::Direction::ToCyclone, k)))) {
                if (path.find('[') != std::string::npos) continue;
                if (path.ends_with(".length")) {
                    seen[path].insert(value == "0" ? "empty" : value == "1" ? "one" : "many");
                } else if (!value.empty() && value[0] == '"') {
                    seen[path].insert(value.starts_with("\"\" ") ? "empty" : "many");
                }
            }
        }
        for (const auto& [path, classes] : seen) {
            EXPECT_TRUE(classes.count("empty")) << name << " " << path << " never empty";
            EXPECT_TRUE(classes.count("many")) << name << " " << path << " never longer than one";
        }
    }
}

TEST(InteropPattern, ValuesUseTheWholeRange) {
    autotrans::msg::Heartbeat h;
    ai::fill<FastReflect>(h, 7);
    EXPECT_GT(h.header().seq(), uint64_t{1} << 32);
    EXPECT_GT(h.samples_received(), uint64_t{1} << 32);
    const double stamp = static_cast<double>(h.header().stamp_ns());
    EXPECT_GT(std::fabs(stamp), 4294967296.0);
    EXPECT_LT(static_cast<int>(h.state()), fr::enum_count(h.state()));

    bool negative = false, positive = false, fractional = true;
    autotrans::msg::VehicleState s;
    ai::fill<FastReflect>(s, 11);
    for (double v : {s.quad_position().x(), s.quad_position().y(), s.quad_position().z(), s.quad_velocity().x(),
                     s.quad_velocity().y(), s.quad_velocity().z(), s.quad_attitude().w(), s.quad_attitude().x()}) {
        negative = negative || v < 0;
        positive = positive || v > 0;
        fractional = fractional && v != std::trunc(v);
    }
    EXPECT_TRUE(negative && positive && fractional);
}

TEST(InteropPattern, OneChangedFieldIsReported) {
    autotrans::msg::Trajectory a;
    ai::fill<FastReflect>(a, 42);
    autotrans::msg::Trajectory b = a;
    b.cost(std::nextafter(b.cost(), 0.0));  // one ulp
    const auto diff = ai::first_difference(ai::dump<FastReflect>(a), ai::dump<FastReflect>(b));
    ASSERT_TRUE(diff.has_value());
    EXPECT_NE(diff->find("cost = "), std::string::npos) << *diff;

    autotrans_msg_Trajectory c{};
    ai::fill<CycloneReflect>(c, 42);
    const std::string before = ai::dump<CycloneReflect>(c);
    ASSERT_EQ(before, ai::dump<FastReflect>(a));
    if (c.pieces._length > 0 && c.pieces._buffer[0].coeffs._length > 0) {
        c.pieces._buffer[0].coeffs._length -= 1;  // a dropped element
        const auto diff2 = ai::first_difference(before, ai::dump<CycloneReflect>(c));
        ASSERT_TRUE(diff2.has_value());
        EXPECT_NE(diff2->find("pieces[0].coeffs.length"), std::string::npos) << *diff2;
        c.pieces._buffer[0].coeffs._length += 1;
    }
    dds_sample_free(&c, &autotrans_msg_Trajectory_desc, DDS_FREE_CONTENTS);
}

}  // namespace
