// interop_fastdds_side: the Fast DDS half, and the driver, of the Fast DDS <->
// Cyclone DDS conformance test. Fast DDS API and fastddsgen-generated types only.
//
// It starts the Cyclone peer (interop_cyclone_peer), and for every contract message
// type T
//   - writes kSamplesPerExchange fill(seedA) samples on interop/to_cyclone/<T> once
//     the peer's reader matched (the peer checks them and prints its verdict);
//   - reads the peer's fill(seedB) samples on interop/from_cyclone/<T> and compares
//     each, line for line, with its own fill(seedB).
// It prints PASS/FAIL per type and direction (with the first differing line) and a
// closing "interop: N types, M exchanges passed, K failed" line, and exits 0 only if
// every exchange passed and the peer exited with status 0.
//
// Usage: interop_fastdds_side --peer PATH [--domain N] [--timeout SECONDS]
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstdarg>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastrtps/config.h>

#include "autotrans_reflect.hpp"
#include "interop_protocol.hpp"
#include "sample_pattern.hpp"

extern char** environ;

namespace {

namespace dds = eprosima::fastdds::dds;
namespace fr = autotrans::reflect;
namespace ai = autotrans::interop;
using eprosima::fastrtps::types::ReturnCode_t;

struct FastReflect {
    template <class T> static constexpr bool is_struct = fr::IsStruct<T>::value;
    template <class T> static constexpr bool is_enum = fr::IsEnum<T>::value;
    template <class T, class V> static void visit(T& m, V&& v) { fr::visit_fields(m, std::forward<V>(v)); }
    template <class E> static int enum_count(E e) { return fr::enum_count(e); }
    template <class E> static const char* const* enum_names(E e) { return fr::enum_names(e); }
};

std::mutex g_print_mutex;

// printf to stdout, one whole line at a time from either thread.
__attribute__((format(printf, 1, 2))) void say(const char* format, ...) {
    std::lock_guard<std::mutex> lock(g_print_mutex);
    va_list args;
    va_start(args, format);
    std::vprintf(format, args);
    va_end(args);
    std::fflush(stdout);
}

eprosima::fastrtps::Duration_t to_fast(std::chrono::nanoseconds ns) {
    return eprosima::fastrtps::Duration_t(static_cast<int32_t>(ns.count() / 1000000000),
                                          static_cast<uint32_t>(ns.count() % 1000000000));
}

// ---------------------------------------------------------------------------------
// The Cyclone peer as a child process: its stdout and stderr come back through a
// pipe, are echoed with a "[cyclone] " prefix, and its VERDICT lines are collected.
class Peer {
public:
    Peer() = default;
    Peer(const Peer&) = delete;
    Peer& operator=(const Peer&) = delete;
    ~Peer() {
        release();
        kill_now();
        if (reader_.joinable()) reader_.join();
    }

    bool start(const std::string& path, const ai::CommonOptions& options) {
        int fds[2];
        int in_fds[2];
        if (pipe2(fds, O_CLOEXEC) != 0 || pipe2(in_fds, O_CLOEXEC) != 0) {
            say("ERROR pipe: %s\n", std::strerror(errno));
            return false;
        }
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_adddup2(&actions, in_fds[0], STDIN_FILENO);
        posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
        posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
        const std::string domain = std::to_string(options.domain);
        const std::string timeout = std::to_string(options.timeout_s);
        std::vector<std::string> args = {path, "--domain", domain, "--timeout", timeout, "--until-stdin-closed"};
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        const int rc = posix_spawn(&pid_, path.c_str(), &actions, nullptr, argv.data(), environ);
        posix_spawn_file_actions_destroy(&actions);
        close(fds[1]);
        close(in_fds[0]);
        stdin_ = in_fds[1];
        if (rc != 0) {
            release();
            close(fds[0]);
            pid_ = -1;
            say("ERROR cannot start the Cyclone peer %s: %s\n", path.c_str(), std::strerror(rc));
            return false;
        }
        running_ = true;
        reader_ = std::thread([this, fd = fds[0]] { read_output(fd); });
        return true;
    }

    bool running() {
        reap(false);
        return running_;
    }

    // Closes the peer's stdin: it may exit once it has acknowledged everything.
    void release() {
        if (stdin_ >= 0) close(stdin_);
        stdin_ = -1;
    }

    // Waits for the peer to exit until the deadline; kills it if it has not.
    void finish(ai::Clock::time_point deadline) {
        release();
        while (running() && ai::Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(20));
        if (running()) {
            say("ERROR the Cyclone peer did not exit in time, killing it\n");
            kill_now();
        }
        if (reader_.joinable()) reader_.join();
    }

    // Exit status, or -1 if it did not exit normally.
    int exit_status() const { return exit_status_; }
    std::string exit_description() const { return exit_description_; }

    std::optional<std::string> verdict(const std::string& type) {
        std::lock_guard<std::mutex> lock(mutex_);
        auto it = verdicts_.find(type);
        if (it == verdicts_.end()) return std::nullopt;
        return it->second;
    }

    std::size_t verdict_count() {
        std::lock_guard<std::mutex> lock(mutex_);
        return verdicts_.size();
    }

private:
    void kill_now() {
        if (pid_ > 0 && running_) {
            ::kill(pid_, SIGKILL);
            reap(true);
        }
    }

    void reap(bool block) {
        if (pid_ <= 0 || !running_) return;
        int status = 0;
        const pid_t r = waitpid(pid_, &status, block ? 0 : WNOHANG);
        if (r == pid_) {
            running_ = false;
            if (WIFEXITED(status)) {
                exit_status_ = WEXITSTATUS(status);
                exit_description_ = "exited with status " + std::to_string(exit_status_);
            } else if (WIFSIGNALED(status)) {
                exit_description_ = std::string("killed by signal ") + strsignal(WTERMSIG(status));
            }
        }
    }

    void read_output(int fd) {
        std::string buffer;
        char chunk[4096];
        while (true) {
            const ssize_t n = read(fd, chunk, sizeof chunk);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) break;
            buffer.append(chunk, static_cast<std::size_t>(n));
            std::size_t pos;
            while ((pos = buffer.find('\n')) != std::string::npos) {
                line(buffer.substr(0, pos));
                buffer.erase(0, pos + 1);
            }
        }
        if (!buffer.empty()) line(buffer);
        close(fd);
    }

    void line(const std::string& text) {
        say("[cyclone] %s\n", text.c_str());
        const std::string prefix = std::string(ai::kVerdictPrefix) + ai::direction_name(ai::Direction::ToCyclone) + " ";
        if (text.rfind(prefix, 0) != 0) return;
        const std::string rest = text.substr(prefix.size());
        const std::size_t space = rest.find(' ');
        if (space == std::string::npos) return;
        std::lock_guard<std::mutex> lock(mutex_);
        verdicts_[rest.substr(0, space)] = rest.substr(space + 1);
    }

    pid_t pid_ = -1;
    int stdin_ = -1;  // write end of the peer's stdin
    bool running_ = false;
    int exit_status_ = -1;
    std::string exit_description_ = "did not run";
    std::thread reader_;
    std::mutex mutex_;
    std::map<std::string, std::string> verdicts_;  // type short name -> "PASS ..." etc.
};

// ---------------------------------------------------------------------------------
struct Entities {
    dds::DomainParticipant* participant = nullptr;
    dds::Publisher* publisher = nullptr;
    dds::Subscriber* subscriber = nullptr;
    dds::DataWriterQos writer_qos;
    dds::DataReaderQos reader_qos;
};

template <class T>
class Exchange {
public:
    const char* name() const { return fr::TypeName<T>::short_name; }

    bool setup(Entities& e) {
        type_ = dds::TypeSupport(new typename fr::PubSubTypeOf<T>::type());
        if (type_.get_type_name() != fr::TypeName<T>::value) {
            say("ERROR %s: fastddsgen type name %s differs from the contract name %s\n", name(),
                type_.get_type_name().c_str(), fr::TypeName<T>::value);
            return false;
        }
        if (type_.register_type(e.participant) != ReturnCode_t::RETCODE_OK) return error("register type");
        const std::string to_name = ai::topic_name(ai::Direction::ToCyclone, name());
        const std::string from_name = ai::topic_name(ai::Direction::FromCyclone, name());
        dds::Topic* to_topic = e.participant->create_topic(to_name, type_.get_type_name(), dds::TOPIC_QOS_DEFAULT);
        dds::Topic* from_topic =
            e.participant->create_topic(from_name, type_.get_type_name(), dds::TOPIC_QOS_DEFAULT);
        if (to_topic == nullptr || from_topic == nullptr) return error("create topic");
        writer_ = e.publisher->create_datawriter(to_topic, e.writer_qos);
        if (writer_ == nullptr) return error("create data writer");
        reader_ = e.subscriber->create_datareader(from_topic, e.reader_qos);
        if (reader_ == nullptr) return error("create data reader");
        return true;
    }

    bool writer_matched() const {
        dds::PublicationMatchedStatus st;
        return writer_->get_publication_matched_status(st) == ReturnCode_t::RETCODE_OK && st.current_count > 0;
    }

    void write_all() {
        written_ = true;
        for (int k = 0; k < ai::kSamplesPerExchange; ++k) {
            T sample;
            ai::fill<FastReflect>(sample, ai::sample_seed(name(), ai::Direction::ToCyclone, k));
            if (!writer_->write(&sample)) {
                write_error_ = "write of sample " + std::to_string(k) + " failed";
                return;
            }
        }
    }

    bool written() const { return written_; }

    bool acknowledged(std::chrono::nanoseconds timeout) {
        return writer_->wait_for_acknowledgments(to_fast(timeout)) == ReturnCode_t::RETCODE_OK;
    }

    void poll() {
        if (done()) return;
        T sample;
        dds::SampleInfo info;
        while (!done() && reader_->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
            if (info.valid_data) check(sample);
        }
        if (done()) say("%s from_cyclone %s: %s\n", passed() ? "PASS" : "FAIL", name(), from_detail().c_str());
    }

    bool done() const { return failure_.has_value() || received_ >= ai::kSamplesPerExchange; }
    bool passed() const { return !failure_ && received_ >= ai::kSamplesPerExchange; }

    std::string from_detail() const {
        if (failure_) return *failure_;
        if (received_ < ai::kSamplesPerExchange) {
            return "TIMEOUT received " + std::to_string(received_) + " of " +
                   std::to_string(ai::kSamplesPerExchange) + " samples";
        }
        return std::to_string(received_) + " samples, " + std::to_string(values_) + " values equal";
    }

    const std::optional<std::string>& write_error() const { return write_error_; }

private:
    void check(const T& received) {
        const int k = received_++;
        T expected;
        ai::fill<FastReflect>(expected, ai::sample_seed(name(), ai::Direction::FromCyclone, k));
        const std::string want = ai::dump<FastReflect>(expected);
        values_ += ai::dump_lines(want);
        if (auto diff = ai::first_difference(want, ai::dump<FastReflect>(received))) {
            failure_ = "sample " + std::to_string(k) + " " + *diff;
        }
    }

    bool error(const char* what) const {
        say("ERROR %s: %s failed\n", name(), what);
        return false;
    }

    dds::TypeSupport type_;
    dds::DataWriter* writer_ = nullptr;
    dds::DataReader* reader_ = nullptr;
    bool written_ = false;
    int received_ = 0;
    std::size_t values_ = 0;
    std::optional<std::string> failure_;
    std::optional<std::string> write_error_;
};

template <class Tuple> struct ExchangesOf;
template <class... Ts> struct ExchangesOf<std::tuple<Ts...>> {
    using type = std::tuple<Exchange<Ts>...>;
};
using Exchanges = ExchangesOf<fr::MessageTypes>::type;

template <class F> void for_each(Exchanges& all, F&& f) {
    std::apply([&](auto&... e) { (f(e), ...); }, all);
}

int usage(const char* argv0) {
    std::fprintf(stderr, "usage: %s --peer PATH [--domain N] [--timeout SECONDS]\n", argv0);
    return 2;
}

// Reliable, transient-local, keep-all, XCDR1 on both readers and writers: the same
// choice as the Cyclone peer's, so nothing is lost to discovery timing.
void set_qos(Entities& e) {
    e.writer_qos = dds::DATAWRITER_QOS_DEFAULT;
    e.writer_qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
    e.writer_qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(5, 0);
    e.writer_qos.durability().kind = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
    e.writer_qos.history().kind = dds::KEEP_ALL_HISTORY_QOS;
    e.writer_qos.representation().m_value = {dds::XCDR_DATA_REPRESENTATION};
    // Cyclone acknowledges in reply to periodic heartbeats; the default period (3 s)
    // would make wait_for_acknowledgments() take seconds.
    e.writer_qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100000000);
    e.reader_qos = dds::DATAREADER_QOS_DEFAULT;
    e.reader_qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
    e.reader_qos.durability().kind = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
    e.reader_qos.history().kind = dds::KEEP_ALL_HISTORY_QOS;
    e.reader_qos.type_consistency().representation.m_value = {dds::XCDR_DATA_REPRESENTATION};
}

int run(const std::string& peer_path, const ai::CommonOptions& options) {
    const auto start = ai::Clock::now();
    const auto deadline =
        start + std::chrono::duration_cast<ai::Clock::duration>(std::chrono::duration<double>(options.timeout_s));
    auto seconds_since_start = [&] { return std::chrono::duration<double>(ai::Clock::now() - start).count(); };

    auto* factory = dds::DomainParticipantFactory::get_instance();
    dds::DomainParticipantQos pqos = dds::PARTICIPANT_QOS_DEFAULT;
    pqos.name("interop_fastdds_side");
    Entities e;
    e.participant = factory->create_participant(static_cast<dds::DomainId_t>(options.domain), pqos);
    if (e.participant == nullptr) {
        say("ERROR cannot create the Fast DDS participant on domain %d\n", options.domain);
        return 2;
    }
    e.publisher = e.participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    e.subscriber = e.participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    set_qos(e);

    auto teardown = [&] {
        e.participant->delete_contained_entities();
        factory->delete_participant(e.participant);
    };

    auto all = std::make_unique<Exchanges>();
    bool ok = e.publisher != nullptr && e.subscriber != nullptr;
    if (ok) for_each(*all, [&](auto& x) { ok = x.setup(e) && ok; });
    if (!ok) {
        teardown();
        return 2;
    }
    constexpr std::size_t kTypes = std::tuple_size_v<Exchanges>;

    Peer peer;
    if (!peer.start(peer_path, options)) {
        teardown();
        return 2;
    }
    say("fastdds: %zu types, %d samples per type and direction, domain %d, timeout %.1f s\n", kTypes,
        ai::kSamplesPerExchange, options.domain, options.timeout_s);

    // Write each type once the peer's reader matched; check what comes back.
    bool peer_gone = false;
    while (true) {
        bool all_written = true;
        bool all_done = true;
        for_each(*all, [&](auto& x) {
            if (!x.written() && x.writer_matched()) x.write_all();
            all_written = all_written && x.written();
            x.poll();
            all_done = all_done && x.done();
        });
        if (all_written && all_done) break;
        if (ai::remaining(deadline).count() == 0 || peer_gone) break;
        peer_gone = !peer.running();  // one more round after the peer exited
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    say("fastdds: from_cyclone samples checked after %.2f s\n", seconds_since_start());

    // Reliability must work across implementations too: every sample written must be
    // acknowledged by the Cyclone reader. The peer stays until we close its stdin.
    const auto ack_deadline = std::max(deadline, ai::Clock::now() + std::chrono::seconds(2));
    std::vector<std::string> unacknowledged;
    for_each(*all, [&](auto& x) {
        if (x.written() && !x.acknowledged(ai::remaining(ack_deadline))) unacknowledged.push_back(x.name());
    });
    peer.finish(deadline + std::chrono::seconds(10));
    const double elapsed = seconds_since_start();

    // Report.
    std::size_t passed = 0;
    std::size_t failed = 0;
    std::string failed_list;
    say("\ninterop results (Fast DDS %s <-> Cyclone DDS, XCDR1):\n", FASTRTPS_VERSION_STR);
    for_each(*all, [&](auto& x) {
        const std::string type = x.name();
        // to_cyclone: the peer's verdict, unless we could not even write.
        std::string to_status;
        std::string to_detail;
        if (!x.written()) {
            to_status = "UNMATCHED";
            to_detail = "no Cyclone reader matched interop/to_cyclone/" + type;
        } else if (x.write_error()) {
            to_status = "WRITE-ERROR";
            to_detail = *x.write_error();
        } else if (std::find(unacknowledged.begin(), unacknowledged.end(), type) != unacknowledged.end()) {
            to_status = "UNACKNOWLEDGED";
            to_detail = "by the Cyclone reader (peer verdict: " + peer.verdict(type).value_or("none") + ")";
        } else if (auto v = peer.verdict(type)) {
            const std::size_t space = v->find(' ');
            to_status = v->substr(0, space);
            to_detail = space == std::string::npos ? "" : v->substr(space + 1);
        } else {
            to_status = "NO-VERDICT";
            to_detail = "from the Cyclone peer";
        }
        const bool to_ok = to_status == "PASS";
        const bool from_ok = x.passed();
        say("  %-4s to_cyclone   %-18s %s\n", to_ok ? "PASS" : "FAIL", type.c_str(),
            (to_ok || to_status == "FAIL" ? to_detail : to_status + " " + to_detail).c_str());
        say("  %-4s from_cyclone %-18s %s\n", from_ok ? "PASS" : "FAIL", type.c_str(), x.from_detail().c_str());
        for (const bool exchange_ok : {to_ok, from_ok}) {
            if (exchange_ok) {
                ++passed;
            } else {
                ++failed;
            }
        }
        if (!to_ok) failed_list += " to_cyclone/" + type;
        if (!from_ok) failed_list += " from_cyclone/" + type;
    });
    say("cyclone peer %s\n", peer.exit_description().c_str());
    const bool peer_ok = peer.exit_status() == 0;
    if (!failed_list.empty()) say("failed:%s\n", failed_list.c_str());
    say("interop: %zu types, %zu exchanges passed, %zu failed (%.2f s)%s\n", kTypes, passed, failed, elapsed,
        peer_ok ? "" : ", cyclone peer did not exit cleanly");

    all.reset();
    teardown();
    return failed == 0 && peer_ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
    ai::CommonOptions options;
    std::string peer_path;
    for (int i = 1; i < argc; ++i) {
        bool handled = false;
        if (!ai::parse_common_option(argc, argv, i, options, handled)) return usage(argv[0]);
        if (handled) continue;
        if (std::string_view(argv[i]) == "--peer" && i + 1 < argc) {
            peer_path = argv[++i];
        } else {
            return usage(argv[0]);
        }
    }
    if (peer_path.empty()) return usage(argv[0]);
    // A dying peer must not take us down through a broken pipe.
    signal(SIGPIPE, SIG_IGN);
    return run(peer_path, options);
}
