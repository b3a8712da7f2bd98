#include "autotrans/mapper/checkpoint.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <type_traits>
#include <vector>

#include "autotrans/mapper/mapper.hpp"

namespace autotrans::mapper {
namespace {

constexpr const char* kFormat = "autotrans-mapper-checkpoint/1";

std::string errno_text() { return std::strerror(errno); }

// The directory part of a path ("." for a bare name), for its fsync after the rename.
std::string directory_of(const std::string& file) {
  const auto slash = file.rfind('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return file.substr(0, slash);
}

void write_all(int fd, const char* data, std::size_t size, const std::string& file, const std::string& temporary) {
  while (size > 0) {
    const ssize_t written = ::write(fd, data, size);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) throw CheckpointError(file, "cannot write " + temporary + ": " + errno_text());
    data += written;
    size -= static_cast<std::size_t>(written);
  }
}

// "key value" on one header line; the value as text.
std::string header_value(std::istream& in, const char* key, const std::string& file) {
  std::string line;
  // A line without its newline is the end of a file cut short.
  if (!std::getline(in, line) || in.eof())
    throw CheckpointError(file, std::string("truncated: the header ends before '") + key + "'");
  const std::string prefix = std::string(key) + " ";
  if (line.compare(0, prefix.size(), prefix) != 0 || line.size() == prefix.size())
    throw CheckpointError(file, std::string("damaged header: expected '") + key + " VALUE', found '" +
                                    line.substr(0, 60) + "'");
  return line.substr(prefix.size());
}

template <typename Number>
Number header_number(std::istream& in, const char* key, const std::string& file) {
  const std::string text = header_value(in, key, file);
  std::istringstream parse(text);
  Number value{};
  parse >> value;
  const bool sign = std::is_unsigned_v<Number> && text.find_first_of("-+") != std::string::npos;
  if (parse.fail() || !parse.eof() || sign || text.find_first_of(" \t") != std::string::npos)
    throw CheckpointError(file, std::string("damaged header: '") + key + " " + text.substr(0, 40) + "' is not a number");
  return value;
}

}  // namespace

CheckpointError::CheckpointError(const std::string& file, const std::string& reason)
    : std::runtime_error("mapper checkpoint " + file + ": " + reason), file_(file) {}

std::uint64_t fnv1a64(const char* data, std::size_t size) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= static_cast<unsigned char>(data[i]);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

void write_checkpoint(const std::string& file, const octomap::OcTree& tree, const CheckpointInfo& info) {
  std::ostringstream body(std::ios::binary);
  if (!tree.write(body)) throw CheckpointError(file, "OctoMap could not serialise the tree");
  const std::string bytes = body.str();
  char hash[17];
  std::snprintf(hash, sizeof(hash), "%016llx", static_cast<unsigned long long>(fnv1a64(bytes.data(), bytes.size())));
  char resolution[40];
  std::snprintf(resolution, sizeof(resolution), "%.17g", tree.getResolution());
  std::string out = std::string(kFormat) + "\nnext_version " + std::to_string(info.next_version) +
                    "\nnewest_frame_ns " + std::to_string(info.newest_frame_ns) + "\nframes " +
                    std::to_string(info.frames) + "\nresolution " + resolution + "\ntree_bytes " +
                    std::to_string(bytes.size()) + "\ntree_fnv1a64 " + hash + "\ntree\n";
  out += bytes;

  const std::string temporary = file + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw CheckpointError(file, "cannot create " + temporary + ": " + errno_text());
  try {
    write_all(fd, out.data(), out.size(), file, temporary);
    if (::fsync(fd) != 0) throw CheckpointError(file, "cannot flush " + temporary + " to the disk: " + errno_text());
  } catch (...) {
    ::close(fd);
    ::unlink(temporary.c_str());
    throw;
  }
  if (::close(fd) != 0) {
    const std::string reason = errno_text();
    ::unlink(temporary.c_str());
    throw CheckpointError(file, "cannot close " + temporary + ": " + reason);
  }
  if (::rename(temporary.c_str(), file.c_str()) != 0) {
    const std::string reason = errno_text();
    ::unlink(temporary.c_str());
    throw CheckpointError(file, "cannot rename " + temporary + " over it: " + reason);
  }
  // The rename itself reaches the disk with the directory (a power loss, not a kill).
  const int dir = ::open(directory_of(file).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

std::optional<Checkpoint> read_checkpoint(const std::string& file, const MapperParams& params) {
  struct stat status {};
  if (::stat(file.c_str(), &status) != 0) {
    if (errno == ENOENT) return std::nullopt;
    throw CheckpointError(file, "cannot be read: " + errno_text());
  }
  if (!S_ISREG(status.st_mode)) throw CheckpointError(file, "not a regular file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CheckpointError(file, "cannot be opened: " + errno_text());
  std::string magic;
  if (!std::getline(in, magic)) throw CheckpointError(file, "empty (not a checkpoint)");
  if (magic != kFormat)
    throw CheckpointError(file, "not a checkpoint: the first line is not '" + std::string(kFormat) + "'");
  Checkpoint checkpoint;
  checkpoint.info.next_version = header_number<std::uint64_t>(in, "next_version", file);
  checkpoint.info.newest_frame_ns = header_number<std::int64_t>(in, "newest_frame_ns", file);
  checkpoint.info.frames = header_number<std::uint64_t>(in, "frames", file);
  const double resolution = header_number<double>(in, "resolution", file);
  const auto tree_bytes = header_number<std::uint64_t>(in, "tree_bytes", file);
  const std::string hash_text = header_value(in, "tree_fnv1a64", file);
  std::string line;
  if (!std::getline(in, line) || in.eof()) throw CheckpointError(file, "truncated: the header ends before 'tree'");
  if (line != "tree") throw CheckpointError(file, "damaged header: expected 'tree', found '" + line.substr(0, 60) + "'");
  if (checkpoint.info.next_version == 0) throw CheckpointError(file, "damaged header: next_version 0");
  if (!(std::abs(resolution - params.resolution) <= 1e-9 * params.resolution))
    throw CheckpointError(file, "its tree has a resolution of " + std::to_string(resolution) + " m, the mapper's is " +
                                    std::to_string(params.resolution) + " m");

  std::vector<char> bytes;
  // Read what is there, but no more than one byte past the stated length.
  constexpr std::uint64_t kLargest = std::uint64_t{1} << 34;  // 16 GiB: a damaged length, not a map
  if (tree_bytes > kLargest) throw CheckpointError(file, "damaged header: tree_bytes " + std::to_string(tree_bytes));
  bytes.resize(static_cast<std::size_t>(tree_bytes) + 1);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  const auto got = static_cast<std::uint64_t>(in.gcount());
  if (in.bad()) throw CheckpointError(file, "cannot be read: " + errno_text());
  if (got < tree_bytes)
    throw CheckpointError(file, "truncated: " + std::to_string(got) + " of " + std::to_string(tree_bytes) +
                                    " bytes of the tree");
  if (got > tree_bytes) throw CheckpointError(file, "damaged: bytes after the tree's " + std::to_string(tree_bytes));
  bytes.resize(static_cast<std::size_t>(tree_bytes));
  char hash[17];
  std::snprintf(hash, sizeof(hash), "%016llx", static_cast<unsigned long long>(fnv1a64(bytes.data(), bytes.size())));
  if (hash_text != hash)
    throw CheckpointError(file, "damaged: the tree's checksum is " + std::string(hash) + ", the header says " +
                                    hash_text.substr(0, 20));

  std::istringstream stream(std::string(bytes.begin(), bytes.end()), std::ios::binary);
  std::unique_ptr<octomap::AbstractOcTree> read(octomap::AbstractOcTree::read(stream));
  auto* tree = dynamic_cast<octomap::OcTree*>(read.get());
  if (!tree) throw CheckpointError(file, "OctoMap cannot read its tree as an OcTree");
  read.release();
  checkpoint.tree.reset(tree);
  if (!(std::abs(tree->getResolution() - params.resolution) <= 1e-9 * params.resolution))
    throw CheckpointError(file, "its tree has a resolution of " + std::to_string(tree->getResolution()) +
                                    " m, the mapper's is " + std::to_string(params.resolution) + " m");
  tree->setProbHit(params.prob_hit);
  tree->setProbMiss(params.prob_miss);
  tree->setClampingThresMin(params.clamping_min);
  tree->setClampingThresMax(params.clamping_max);
  tree->setOccupancyThres(params.occupancy_threshold);
  return checkpoint;
}

}  // namespace autotrans::mapper
