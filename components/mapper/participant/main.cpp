// autotrans-mapper: the mapper on the bus (glue only; the mapper is autotrans_mapper).
//
// Reads every <vehicle>/depth_points frame (PointCloud: points in the sensor frame, the
// sensor pose in world) and publishes <vehicle>/map (MapUpdate, latched) every
// 1/rate_hz seconds of the node's clock: the frames received since the last period are
// fused into the OctoMap, then the next update goes out, an increment on the previous
// version or a full map (first, every full_period_s once increments went out, or when
// an increment would be larger; mapper.hpp). Nothing is published before the first
// frame (a mapper restored from its checkpoint publishes the tree at once), nor when
// nothing changed. An update's header.stamp_ns is the capture stamp of
// the newest frame it contains, so a reader can tell how old the map is.
//
// In lockstep (--clock sim --lockstep) the frames fused at a step are those a clock
// named (runtime/sample_queue.hpp), so a run maps the same every time.
//
// With checkpoint_file set (config/mapper.yaml) the whole tree is checkpointed there
// (mapper/checkpoint.hpp: written to a temporary file, flushed, renamed over it) every
// checkpoint_period_s of the clock while frames arrive, and read at start: a mapper that
// died and was started again publishes the restored tree as a full map at once (stamped
// with its newest frame) and goes on from it. Versions: each checkpoint reserves the
// versions below its next_version, and this mapper writes a new checkpoint before it
// publishes one at or above the reservation on disk, so a restarted mapper's versions
// (from next_version on) are above every version the old one published. A checkpoint
// that cannot be read is refused (exit 1, the file named): starting empty would publish
// an empty full map, and every reader would forget the obstacles it holds.
//
// Outside lockstep a reader that matched the map's writer since the last update gets a
// full map at the next one.
//
//   autotrans-mapper [--config FILE] [--set key=value ...] [runtime flags]
#include <octomap/OcTree.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <spdlog/fmt/fmt.h>

#include "autotrans/mapper/checkpoint.hpp"
#include "autotrans/mapper/mapper.hpp"
#include "autotrans/runtime/node.hpp"
#include "autotrans/runtime/participant_args.hpp"
#include "autotrans/runtime/sample_queue.hpp"

using namespace autotrans;
using runtime::ConfigError;
using runtime::QosProfile;

namespace {

// Depth frames that may wait between two periods (20 Hz frames, 10 Hz updates: 2).
constexpr std::size_t kQueuedFrames = 16;

int run(std::vector<std::string> args) {
  const std::string file = runtime::config_dir() + "/mapper.yaml";
  const runtime::Params values = runtime::load_participant_params(mapper::MapperParams::schema(), file, args);
  auto node_options = runtime::node_options_from_args("mapper", args);
  if (!args.empty()) throw ConfigError("", 0, args[0], "unexpected argument");
  mapper::MapperParams params;
  try {
    params = mapper::MapperParams::from(values);
  } catch (const std::invalid_argument& error) {
    throw ConfigError(file, 0, "mapper parameters", error.what());
  }
  mapper::Mapper mapper(params);
  const auto period = std::chrono::nanoseconds(std::llround(1e9 / params.rate_hz));

  // The checkpoint: what this mapper goes on from, and the versions it reserves.
  const bool checkpointing = !params.checkpoint_file.empty();
  // Versions a checkpoint reserves beyond the last published: two checkpoint periods of
  // updates, so that the timed checkpoints renew the reservation before it runs out.
  const auto reserve = static_cast<uint64_t>(
      std::max(16.0, std::ceil(2.0 * params.checkpoint_period_s * params.rate_hz)));
  uint64_t reserved = 0;            // next_version of the newest checkpoint on disk
  uint64_t frames_restored = 0;     // frames in the tree this mapper started from
  int64_t newest_frame_ns = 0;
  bool restored = false;
  std::string start_message;  // logged once the node (and its logger) exists
  // Read before the node joins the bus: a refused checkpoint publishes nothing.
  if (checkpointing) {
    std::optional<mapper::Checkpoint> checkpoint;
    try {
      checkpoint = mapper::read_checkpoint(params.checkpoint_file, params);
    } catch (const mapper::CheckpointError& error) {
      throw std::runtime_error(std::string(error.what()) +
                               "; refused (starting with an empty map would make every reader forget its obstacles): "
                               "move or delete the file to start with an empty map");
    }
    if (checkpoint) {
      std::size_t leaves = 0, occupied = 0;
      for (auto it = checkpoint->tree->begin_leafs(), end = checkpoint->tree->end_leafs(); it != end; ++it) {
        ++leaves;
        occupied += checkpoint->tree->isNodeOccupied(*it);
      }
      reserved = checkpoint->info.next_version;
      frames_restored = checkpoint->info.frames;
      newest_frame_ns = checkpoint->info.newest_frame_ns;
      mapper.restore(std::move(checkpoint->tree), checkpoint->info.next_version);
      restored = true;
      start_message = fmt::format(
          "restored the map from checkpoint {}: {} leaves ({} occupied), {} frames, newest frame at t = {:.3f} s; "
          "versions go on from {}",
          params.checkpoint_file, leaves, occupied, frames_restored, 1e-9 * static_cast<double>(newest_frame_ns),
          reserved);
    } else {
      start_message = "no checkpoint " + params.checkpoint_file + " yet: starting with an empty map";
    }
  }
  uint64_t checkpoints = 0, checkpoint_failures = 0;
  double checkpoint_ms = 0.0, checkpoint_max_ms = 0.0;
  std::optional<int64_t> last_checkpoint_ns;
  uint64_t frames_at_checkpoint = 0;
  std::string checkpoint_problem;  // the last failure, until a write succeeds
  // Writes the tree now, reserving the versions below next_version; false when it failed
  // (logged; the previous checkpoint stays).
  const auto write_checkpoint = [&](uint64_t next_version, int64_t now_ns) {
    const auto start = std::chrono::steady_clock::now();
    try {
      mapper::CheckpointInfo info;
      info.next_version = next_version;
      info.newest_frame_ns = newest_frame_ns;
      info.frames = frames_restored + mapper.counters().clouds_fused;
      mapper::write_checkpoint(params.checkpoint_file, mapper.tree(), info);
    } catch (const mapper::CheckpointError& error) {
      ++checkpoint_failures;
      checkpoint_problem = error.what();
      spdlog::error("{} ({} failed so far); the file keeps the previous checkpoint", error.what(), checkpoint_failures);
      return false;
    }
    checkpoint_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    checkpoint_max_ms = std::max(checkpoint_max_ms, checkpoint_ms);
    ++checkpoints;
    reserved = next_version;
    last_checkpoint_ns = now_ns;
    frames_at_checkpoint = mapper.counters().clouds_fused;
    checkpoint_problem.clear();
    spdlog::debug("checkpoint {} written in {:.1f} ms (versions below {} reserved)", params.checkpoint_file,
                  checkpoint_ms, next_version);
    return true;
  };

  runtime::Node node(node_options);
  if (!start_message.empty()) spdlog::info("{}", start_message);
  runtime::SampleQueue<msg::PointCloud> frames(node, node.ns("depth_points"), QosProfile::Sensor, kQueuedFrames);
  auto map_pub = node.publisher<msg::MapUpdate>(node.ns("map"), QosProfile::Latched);

  double last_age_ms = 0.0;
  const bool lockstep = node_options.lockstep;
  size_t readers_seen = 0;  // readers of the map matched at the last period
  uint64_t publish_failures = 0;
  node.every(period, [&] {
    for (const msg::PointCloud& frame : frames.take()) {
      const auto& p = frame.sensor_position();
      const auto& q = frame.sensor_attitude();
      mapper.fuse(frame.points_xyz().data(), frame.points_xyz().size() / 3, Eigen::Vector3d(p.x(), p.y(), p.z()),
                  Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()), frame.max_range());
      newest_frame_ns = std::max(newest_frame_ns, frame.header().stamp_ns());
    }
    // A restored mapper publishes its tree at once; a fresh one waits for a frame.
    if (mapper.counters().clouds_fused == 0 && !restored) return;
    const int64_t now_ns = node.now_ns();
    // Outside lockstep a reader that matched since the last update gets a full map now:
    // latched keeps one sample, so one that matched after a (re)started mapper's first
    // full map would otherwise be handed an increment and wait up to full_period_s. In
    // lockstep every reader matches before the clock starts, and the stream stays the
    // same from run to run.
    bool new_reader = false;
    if (!lockstep) {
      const size_t readers = map_pub->matched();
      new_reader = readers > readers_seen;
      readers_seen = readers;
    }
    auto update = mapper.next_update(1e-9 * static_cast<double>(now_ns), new_reader);
    bool checkpointed = false;
    // Never a version the newest checkpoint on disk does not reserve: a mapper restored
    // from it would publish that version again.
    if (checkpointing && update && update->version >= reserved)
      checkpointed = write_checkpoint(update->version + reserve, now_ns);
    if (checkpointing && !checkpointed && mapper.counters().clouds_fused > frames_at_checkpoint &&
        (!last_checkpoint_ns || now_ns - *last_checkpoint_ns >= std::llround(1e9 * params.checkpoint_period_s)))
      write_checkpoint(mapper.version() + 1 + reserve, now_ns);
    if (!update) return;
    msg::MapUpdate out;
    out.header().stamp_ns(newest_frame_ns);
    out.version(update->version);
    out.base_version(update->base_version);
    out.full(update->full);
    out.resolution(update->resolution);
    out.octomap_binary(std::move(update->octomap_binary));
    if (!map_pub->publish(out)) {
      ++publish_failures;
      spdlog::error("map version {} not published ({} so far); the next full map replaces it", update->version,
                    publish_failures);
    }
    last_age_ms = 1e-6 * static_cast<double>(now_ns - newest_frame_ns);
    const mapper::MapperCounters& c = mapper.counters();
    std::string detail =
        fmt::format("mapping: {} frames fused ({} points), {} updates ({} full), {} bytes, version {}, "
                    "{:.0f} ms after its newest frame, {} frames dropped waiting",
                    c.clouds_fused, c.points_fused, c.updates, c.full_updates, c.bytes, update->version, last_age_ms,
                    frames.dropped());
    if (checkpointing)
      detail += checkpoint_problem.empty()
                    ? fmt::format(", {} checkpoints ({:.1f} ms the last)", checkpoints, checkpoint_ms)
                    : "; checkpoint not written: " + checkpoint_problem;
    node.set_state(checkpoint_problem.empty() ? msg::PARTICIPANT_RUNNING : msg::PARTICIPANT_DEGRADED, detail);
  });
  node.set_state(msg::PARTICIPANT_RUNNING, "waiting for " + node.ns("depth_points"));
  node.spin();
  const mapper::MapperCounters& c = mapper.counters();
  std::printf("mapper: %llu frames fused, %llu updates published (%llu full), %llu bytes, %llu samples rejected\n",
              static_cast<unsigned long long>(c.clouds_fused), static_cast<unsigned long long>(c.updates),
              static_cast<unsigned long long>(c.full_updates), static_cast<unsigned long long>(c.bytes),
              static_cast<unsigned long long>(node.counters().rejected.load()));
  if (checkpointing)
    std::printf("mapper: %llu checkpoints written to %s (%.1f ms the last, %.1f ms at most), %llu failed\n",
                static_cast<unsigned long long>(checkpoints), params.checkpoint_file.c_str(), checkpoint_ms,
                checkpoint_max_ms, static_cast<unsigned long long>(checkpoint_failures));
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return runtime::participant_main("autotrans-mapper", argc, argv, run); }
