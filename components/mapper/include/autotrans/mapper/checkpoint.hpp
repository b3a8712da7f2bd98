#pragma once
// The mapper's checkpoint: its whole OctoMap on disk, so that a mapper that died (a
// SIGKILL, a crash) and was started again goes on from the map it had instead of an
// empty one, whose first full map would make every reader forget what was seen.
//
// The file (autotrans-mapper-checkpoint/1) is a short text header, then the tree as
// OctoMap's own .ot stream (AbstractOcTree::write: every node's log-odds, so the
// restored tree fuses on exactly as the old one would have):
//
//   autotrans-mapper-checkpoint/1
//   next_version 131          the first version a mapper restored from it publishes
//   newest_frame_ns 7250000000  capture stamp of the newest depth frame in the tree
//   frames 140                frames fused into the tree, over every life of the mapper
//   resolution 0.1            m, the tree's
//   tree_bytes 48213          length of the .ot stream after the header
//   tree_fnv1a64 9b0c...      FNV-1a (64 bit) of that stream
//   tree
//   <tree_bytes bytes: OctoMap .ot>
//
// `next_version` is a reservation: the writer publishes no version at or above the
// next_version of the newest checkpoint on disk (it writes a new checkpoint first), so a
// mapper restored from it continues with versions no reader has seen from the old one,
// and an increment of the new mapper can never meet a reader's map of the same version
// from the old one.
//
// A write goes to `<file>.tmp` in the same directory, is flushed to the disk (fsync),
// and renamed over the file (then the directory is flushed): whenever the writer dies,
// the file is the previous checkpoint or the new one, complete. A reader checks the
// header, the length and the checksum before it hands the stream to OctoMap, so a
// truncated or damaged file is refused with the file named instead of being parsed.
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace octomap {
class OcTree;
}

namespace autotrans::mapper {

struct MapperParams;

// A checkpoint that cannot be written or read; what() names the file and the reason.
class CheckpointError : public std::runtime_error {
 public:
  CheckpointError(const std::string& file, const std::string& reason);
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

struct CheckpointInfo {
  std::uint64_t next_version = 1;
  std::int64_t newest_frame_ns = 0;
  std::uint64_t frames = 0;
};

struct Checkpoint {
  CheckpointInfo info;
  std::unique_ptr<octomap::OcTree> tree;  // configured with the reader's parameters (make_tree)
};

// Writes `tree` and `info` to `file` atomically (above). Throws CheckpointError (the
// temporary file removed) when any step fails; `file` is then the previous checkpoint.
void write_checkpoint(const std::string& file, const octomap::OcTree& tree, const CheckpointInfo& info);

// The checkpoint in `file`, or nothing when there is no such file. Throws
// CheckpointError naming the file when it cannot be read, is not a checkpoint, is
// truncated or damaged (length, checksum), or holds a tree of another resolution than
// `params.resolution`. The tree gets the parameters' sensor model, clamping and
// threshold (make_tree); its nodes keep their log-odds.
std::optional<Checkpoint> read_checkpoint(const std::string& file, const MapperParams& params);

// FNV-1a, 64 bit, of `size` bytes (the checkpoint's checksum).
std::uint64_t fnv1a64(const char* data, std::size_t size);

}  // namespace autotrans::mapper
