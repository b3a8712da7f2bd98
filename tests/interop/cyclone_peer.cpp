// interop_cyclone_peer: the Cyclone DDS half of the Fast DDS <-> Cyclone DDS
// conformance test. Cyclone C API and idlc-generated types only.
//
// For every contract message type T it
//   - reads kSamplesPerExchange samples on interop/to_cyclone/<T> (written by the
//     Fast DDS side) and compares each, line for line, with its own fill(seedA);
//   - writes fill(seedB) samples on interop/from_cyclone/<T> once a reader matched.
// It prints one "VERDICT to_cyclone <T> PASS|FAIL|TIMEOUT ..." line per type and
// exits 0 when every type passed, 1 when one failed, 2 on timeout or setup error.
//
// Usage: interop_cyclone_peer [--domain N] [--timeout SECONDS] [--until-stdin-closed]
//   --until-stdin-closed: before exiting, wait (bounded) until stdin reaches end of
//   file, i.e. until the Fast DDS side is done, so that our participant does not
//   vanish while its writers still wait for our acknowledgements.
#include <dds/dds.h>
#include <dds/version.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <array>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <tuple>
#include <utility>

#include "autotrans_cyclone_reflect.hpp"
#include "interop_protocol.hpp"
#include "sample_pattern.hpp"

namespace {

namespace cr = autotrans::cyclone_reflect;
namespace ai = autotrans::interop;

struct CycloneReflect {
    template <class T> static constexpr bool is_struct = cr::IsStruct<T>::value;
    template <class T> static constexpr bool is_enum = cr::IsEnum<T>::value;
    template <class T, class V> static void visit(T& m, V&& v) { cr::visit_fields(m, std::forward<V>(v)); }
    template <class E> static int enum_count(E e) { return cr::enum_count(e); }
    template <class E> static const char* const* enum_names(E e) { return cr::enum_names(e); }
    static void* alloc(std::size_t bytes) { return dds_alloc(bytes); }
};

dds_duration_t to_dds(std::chrono::nanoseconds ns) { return static_cast<dds_duration_t>(ns.count()); }

// XCDR1 is what Fast DDS 2.9 reads and writes (plain CDR): it is the only
// representation offered by our writers and accepted by our readers.
const dds_data_representation_id_t kXcdr1[] = {DDS_DATA_REPRESENTATION_XCDR1};

const char* representation_name(dds_data_representation_id_t r) {
    switch (r) {
        case DDS_DATA_REPRESENTATION_XCDR1: return "XCDR1";
        case DDS_DATA_REPRESENTATION_XCDR2: return "XCDR2";
        case DDS_DATA_REPRESENTATION_XML: return "XML";
        default: return "?";
    }
}

// The representations in effect on a reader or writer, e.g. "XCDR1".
std::string effective_representation(dds_entity_t entity) {
    dds_qos_t* qos = dds_create_qos();
    std::string text;
    if (dds_get_qos(entity, qos) == DDS_RETCODE_OK) {
        uint32_t n = 0;
        dds_data_representation_id_t* values = nullptr;
        if (dds_qget_data_representation(qos, &n, &values)) {
            for (uint32_t i = 0; i < n; ++i) {
                if (i > 0) text += ',';
                text += representation_name(values[i]);
            }
            dds_free(values);
        }
    }
    dds_delete_qos(qos);
    return text.empty() ? "(unset)" : text;
}

template <class T>
class Exchange {
public:
    const char* name() const { return cr::TypeName<T>::short_name; }

    bool setup(dds_entity_t participant, const dds_qos_t* qos) {
        const dds_topic_descriptor_t* desc = cr::DescriptorOf<T>::get();
        if (std::strcmp(desc->m_typename, cr::TypeName<T>::value) != 0) {
            std::printf("ERROR %s: idlc type name %s differs from the contract name %s\n", name(), desc->m_typename,
                        cr::TypeName<T>::value);
            return false;
        }
        const std::string in_name = ai::topic_name(ai::Direction::ToCyclone, name());
        const std::string out_name = ai::topic_name(ai::Direction::FromCyclone, name());
        const dds_entity_t in_topic = dds_create_topic(participant, desc, in_name.c_str(), qos, nullptr);
        const dds_entity_t out_topic = dds_create_topic(participant, desc, out_name.c_str(), qos, nullptr);
        if (in_topic < 0 || out_topic < 0) return error("create topic", in_topic < 0 ? in_topic : out_topic);
        reader_ = dds_create_reader(participant, in_topic, qos, nullptr);
        if (reader_ < 0) return error("create reader", reader_);
        writer_ = dds_create_writer(participant, out_topic, qos, nullptr);
        if (writer_ < 0) return error("create writer", writer_);
        condition_ = dds_create_readcondition(reader_, DDS_ANY_STATE);
        if (condition_ < 0) return error("create read condition", condition_);
        return true;
    }

    dds_entity_t condition() const { return condition_; }
    dds_entity_t reader() const { return reader_; }
    dds_entity_t writer() const { return writer_; }

    bool writer_matched() const {
        dds_publication_matched_status_t st{};
        return dds_get_publication_matched_status(writer_, &st) == DDS_RETCODE_OK && st.current_count > 0;
    }

    // Writes the seedB samples; false (and a message) on a write error.
    bool write_all() {
        const dds_topic_descriptor_t* desc = cr::DescriptorOf<T>::get();
        for (int k = 0; k < ai::kSamplesPerExchange; ++k) {
            T sample{};
            ai::fill<CycloneReflect>(sample, ai::sample_seed(name(), ai::Direction::FromCyclone, k));
            const dds_return_t rc = dds_write(writer_, &sample);
            dds_sample_free(&sample, desc, DDS_FREE_CONTENTS);
            if (rc != DDS_RETCODE_OK) return error("write", rc);
        }
        return true;
    }

    // Takes whatever arrived and checks it; prints the verdict once complete.
    void poll() {
        if (done()) return;
        constexpr int kBatch = 8;
        std::array<void*, kBatch> samples{};
        std::array<dds_sample_info_t, kBatch> infos{};
        const int32_t n = dds_take(reader_, samples.data(), infos.data(), kBatch, kBatch);
        if (n < 0) {
            failure_ = std::string("take failed: ") + dds_strretcode(n);
        }
        for (int32_t i = 0; i < n; ++i) {
            if (!infos[static_cast<std::size_t>(i)].valid_data) continue;
            check(*static_cast<const T*>(samples[static_cast<std::size_t>(i)]));
        }
        if (n > 0) dds_return_loan(reader_, samples.data(), n);
        if (done()) report();
    }

    bool done() const { return failure_.has_value() || received_ >= ai::kSamplesPerExchange; }
    bool passed() const { return !failure_ && received_ >= ai::kSamplesPerExchange; }
    bool timed_out() const { return !done(); }

    void report_timeout() {
        std::printf("VERDICT to_cyclone %s TIMEOUT received %d of %d samples\n", name(), received_,
                    ai::kSamplesPerExchange);
    }

private:
    void check(const T& received) {
        if (done()) return;
        const int k = received_++;
        T expected{};
        ai::fill<CycloneReflect>(expected, ai::sample_seed(name(), ai::Direction::ToCyclone, k));
        const std::string want = ai::dump<CycloneReflect>(expected);
        dds_sample_free(&expected, cr::DescriptorOf<T>::get(), DDS_FREE_CONTENTS);
        const std::string got = ai::dump<CycloneReflect>(received);
        values_ += ai::dump_lines(want);
        if (auto diff = ai::first_difference(want, got)) {
            failure_ = "sample " + std::to_string(k) + " " + *diff;
        }
    }

    void report() const {
        if (failure_) {
            std::printf("VERDICT to_cyclone %s FAIL %s\n", name(), failure_->c_str());
        } else {
            std::printf("VERDICT to_cyclone %s PASS %d samples, %zu values equal\n", name(), received_, values_);
        }
    }

    bool error(const char* what, dds_return_t rc) const {
        std::printf("ERROR %s: %s: %s\n", name(), what, dds_strretcode(rc));
        return false;
    }

    dds_entity_t reader_ = 0;
    dds_entity_t writer_ = 0;
    dds_entity_t condition_ = 0;
    int received_ = 0;
    std::size_t values_ = 0;
    std::optional<std::string> failure_;
};

template <class Tuple> struct ExchangesOf;
template <class... Ts> struct ExchangesOf<std::tuple<Ts...>> {
    using type = std::tuple<Exchange<Ts>...>;
};
using Exchanges = ExchangesOf<cr::MessageTypes>::type;

template <class F> void for_each(Exchanges& all, F&& f) {
    std::apply([&](auto&... e) { (f(e), ...); }, all);
}

int usage(const char* argv0) {
    std::fprintf(stderr, "usage: %s [--domain N] [--timeout SECONDS] [--until-stdin-closed]\n", argv0);
    return 2;
}

// Reads and discards stdin until end of file or the deadline.
void wait_for_stdin_eof(ai::Clock::time_point deadline) {
    char buffer[256];
    while (true) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(ai::remaining(deadline));
        if (left.count() <= 0) {
            std::printf("ERROR stdin not closed before the deadline\n");
            return;
        }
        pollfd p{STDIN_FILENO, POLLIN, 0};
        const int r = ::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
        if (r < 0 && errno != EINTR) return;
        if (r > 0 && ::read(STDIN_FILENO, buffer, sizeof buffer) <= 0) return;
    }
}

int run(const ai::CommonOptions& options, bool until_stdin_closed) {
    const auto deadline = ai::Clock::now() + std::chrono::duration_cast<ai::Clock::duration>(
                                                 std::chrono::duration<double>(options.timeout_s));
    const dds_entity_t participant = dds_create_participant(options.domain, nullptr, nullptr);
    if (participant < 0) {
        std::printf("ERROR create participant: %s\n", dds_strretcode(participant));
        return 2;
    }

    // Reliable, transient-local, keep-all, XCDR1, on topics, readers and writers
    // alike: samples written before the remote reader matched are still delivered.
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(5));
    dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
    dds_qset_data_representation(qos, 1, kXcdr1);

    Exchanges all;
    bool ok = true;
    for_each(all, [&](auto& e) { ok = e.setup(participant, qos) && ok; });
    dds_delete_qos(qos);
    if (!ok) {
        dds_delete(participant);
        return 2;
    }
    {
        auto& first = std::get<0>(all);
        const std::string w = effective_representation(first.writer());
        const std::string r = effective_representation(first.reader());
        std::printf("cyclone: Cyclone DDS %s, %zu types, data representation writer=%s reader=%s\n", DDS_VERSION,
                    std::tuple_size_v<Exchanges>, w.c_str(), r.c_str());
        if (w != "XCDR1" || r != "XCDR1") {
            std::printf("ERROR data representation is not XCDR1 only\n");
            dds_delete(participant);
            return 2;
        }
    }

    const dds_entity_t waitset = dds_create_waitset(participant);
    for_each(all, [&](auto& e) { dds_waitset_attach(waitset, e.condition(), 0); });

    // Write each type as soon as the Fast DDS reader of its topic matched, and check
    // what arrives meanwhile.
    constexpr std::size_t kTypes = std::tuple_size_v<Exchanges>;
    std::array<bool, kTypes> written{};
    std::size_t write_errors = 0;
    while (true) {
        std::size_t index = 0;
        bool all_written = true;
        bool all_done = true;
        for_each(all, [&](auto& e) {
            if (!written[index] && e.writer_matched()) {
                written[index] = true;
                if (!e.write_all()) ++write_errors;
            }
            all_written = all_written && written[index];
            e.poll();
            all_done = all_done && e.done();
            ++index;
        });
        if ((all_written && all_done) || ai::remaining(deadline).count() == 0) break;
        const auto wait = std::min<std::chrono::nanoseconds>(ai::remaining(deadline), std::chrono::milliseconds(50));
        dds_waitset_wait(waitset, nullptr, 0, to_dds(wait));
    }

    std::size_t passed = 0;
    std::size_t failed = 0;
    std::size_t timeouts = 0;
    std::size_t index = 0;
    for_each(all, [&](auto& e) {
        if (!written[index]) {
            std::printf("ERROR %s: no reader matched interop/from_cyclone/%s, nothing written\n", e.name(), e.name());
        }
        if (e.timed_out()) {
            e.report_timeout();
            ++timeouts;
        } else if (e.passed()) {
            ++passed;
        } else {
            ++failed;
        }
        ++index;
    });
    const std::size_t unwritten = static_cast<std::size_t>(std::count(written.begin(), written.end(), false));

    // Stay until the Fast DDS readers acknowledged everything we wrote.
    const auto ack_deadline = std::max(deadline, ai::Clock::now() + std::chrono::seconds(2));
    std::size_t unacknowledged = 0;
    for_each(all, [&](auto& e) {
        const dds_return_t rc = dds_wait_for_acks(e.writer(), to_dds(ai::remaining(ack_deadline)));
        if (rc != DDS_RETCODE_OK) {
            ++unacknowledged;
            std::printf("ERROR %s: samples on interop/from_cyclone/%s not acknowledged: %s\n", e.name(), e.name(),
                        dds_strretcode(rc));
        }
    });
    if (until_stdin_closed) wait_for_stdin_eof(deadline + std::chrono::seconds(10));
    dds_delete(participant);

    std::printf("cyclone: to_cyclone %zu passed, %zu failed, %zu timed out; from_cyclone %zu not written, %zu "
                "write errors, %zu not acknowledged\n",
                passed, failed, timeouts, unwritten, write_errors, unacknowledged);
    if (failed > 0) return 1;
    if (timeouts > 0 || unwritten > 0 || write_errors > 0 || unacknowledged > 0) return 2;
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    // Line-buffered even into a pipe: the Fast DDS side reads verdicts as they come.
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    // Do not outlive the Fast DDS side that started us.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    ai::CommonOptions options;
    bool until_stdin_closed = false;
    for (int i = 1; i < argc; ++i) {
        bool handled = false;
        if (!ai::parse_common_option(argc, argv, i, options, handled)) return usage(argv[0]);
        if (handled) continue;
        if (std::string_view(argv[i]) == "--until-stdin-closed") {
            until_stdin_closed = true;
        } else {
            return usage(argv[0]);
        }
    }
    return run(options, until_stdin_closed);
}
