// The mapper's checkpoint (checkpoint.hpp): the tree comes back leaf for leaf (key,
// depth, log-odds), a restored mapper goes on from it (a full map first, at the reserved
// version, then fusion exactly as the old tree would have), a truncated, damaged or
// foreign file is refused with the file named, and neither a kill during a write nor a
// failed write ever leaves a partial checkpoint in the file's place.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "autotrans/mapper/checkpoint.hpp"
#include "autotrans/mapper/mapper.hpp"

namespace autotrans::mapper {
namespace {

namespace fs = std::filesystem;

// A directory of its own for each test, removed after it.
class CheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char name[] = "/tmp/mapper-checkpoint-test.XXXXXX";
    ASSERT_NE(mkdtemp(name), nullptr);
    dir_ = name;
    file_ = dir_ + "/map.checkpoint";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string dir_, file_;
};

// A wall 3 m ahead seen from a few poses: occupied, free and unknown space, log-odds of
// several values (hits and misses accumulate differently along the rays).
std::vector<float> wall(double distance, double half, double step) {
  std::vector<float> xyz;
  for (double y = -half; y <= half + 1e-9; y += step)
    for (double z = -half; z <= half + 1e-9; z += step)
      xyz.insert(xyz.end(), {static_cast<float>(distance), static_cast<float>(y), static_cast<float>(z)});
  return xyz;
}

void fuse_frame(Mapper& mapper, int i) {
  const std::vector<float> xyz = wall(3.05 - 0.02 * i, 1.0 + 0.05 * i, 0.07);
  mapper.fuse(xyz.data(), xyz.size() / 3, Eigen::Vector3d(0.1 * i, 0.03 * i, 1.0),
              Eigen::Quaterniond(Eigen::AngleAxisd(0.05 * i, Eigen::Vector3d::UnitZ())), 8.0);
}

struct Leaf {
  octomap::OcTreeKey key;
  unsigned depth;
  float log_odds;
};

std::vector<Leaf> leaves_of(const octomap::OcTree& tree) {
  std::vector<Leaf> out;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
    out.push_back({it.getKey(), it.getDepth(), it->getLogOdds()});
  return out;
}

void expect_same_leaves(const octomap::OcTree& a, const octomap::OcTree& b) {
  const std::vector<Leaf> la = leaves_of(a), lb = leaves_of(b);
  ASSERT_EQ(la.size(), lb.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < la.size(); ++i)
    differ += !(la[i].key == lb[i].key && la[i].depth == lb[i].depth && la[i].log_odds == lb[i].log_odds);
  EXPECT_EQ(differ, 0u) << "of " << la.size() << " leaves";
  EXPECT_EQ(a.size(), b.size());
}

std::string contents(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void put(const std::string& file, const std::string& bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << bytes;
}

// read_checkpoint throws a CheckpointError that names the file and says `reason`.
void expect_refused(const std::string& file, const MapperParams& params, const std::string& reason) {
  try {
    read_checkpoint(file, params);
    ADD_FAILURE() << file << " was read; expected it refused (" << reason << ")";
  } catch (const CheckpointError& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find(file), std::string::npos) << what;
    EXPECT_NE(what.find(reason), std::string::npos) << what;
    EXPECT_EQ(error.file(), file);
  }
}

TEST_F(CheckpointTest, TheTreeComesBackLeafForLeafWithItsInfo) {
  Mapper mapper(MapperParams{});
  for (int i = 0; i < 6; ++i) fuse_frame(mapper, i);
  ASSERT_GT(mapper.tree().getNumLeafNodes(), 1000u);
  CheckpointInfo info;
  info.next_version = 131;
  info.newest_frame_ns = 7'250'000'000;
  info.frames = 6;
  write_checkpoint(file_, mapper.tree(), info);
  EXPECT_FALSE(fs::exists(file_ + ".tmp"));
  MapperParams reader;  // another sensor model than the writer's
  reader.prob_hit = 0.8;
  reader.clamping_max = 0.95;
  auto checkpoint = read_checkpoint(file_, reader);
  ASSERT_TRUE(checkpoint.has_value());
  EXPECT_EQ(checkpoint->info.next_version, 131u);
  EXPECT_EQ(checkpoint->info.newest_frame_ns, 7'250'000'000);
  EXPECT_EQ(checkpoint->info.frames, 6u);
  expect_same_leaves(mapper.tree(), *checkpoint->tree);
  // Its sensor model is the reader's parameters' (OctoMap keeps them as floats).
  EXPECT_NEAR(checkpoint->tree->getProbHit(), 0.8, 1e-6);
  EXPECT_NEAR(checkpoint->tree->getClampingThresMax(), 0.95, 1e-6);
}

TEST_F(CheckpointTest, NoFileIsNoCheckpoint) { EXPECT_FALSE(read_checkpoint(file_, MapperParams{}).has_value()); }

TEST_F(CheckpointTest, ARestoredMapperPublishesTheTreeFirstAtTheReservedVersionThenFusesOnAsTheOldOne) {
  Mapper old_mapper(MapperParams{});
  for (int i = 0; i < 4; ++i) fuse_frame(old_mapper, i);
  for (double t = 0.0; t < 0.35; t += 0.1) old_mapper.next_update(t);
  ASSERT_EQ(old_mapper.version(), 1u);  // one full map: the later calls had nothing new
  CheckpointInfo info;
  info.next_version = old_mapper.version() + 17;
  write_checkpoint(file_, old_mapper.tree(), info);

  Mapper restored(MapperParams{});
  auto checkpoint = read_checkpoint(file_, MapperParams{});
  ASSERT_TRUE(checkpoint.has_value());
  restored.restore(std::move(checkpoint->tree), checkpoint->info.next_version);
  // Nothing changed since the restore, and still a full map goes out: the tree.
  auto first = restored.next_update(100.0);
  ASSERT_TRUE(first.has_value());
  EXPECT_TRUE(first->full);
  EXPECT_EQ(first->version, 18u);
  EXPECT_EQ(first->octomap_binary, old_mapper.full_blob());
  EXPECT_FALSE(restored.next_update(100.1).has_value());  // then nothing until something changes
  // The same frame fused into both: the same tree, and an increment on version 18.
  fuse_frame(old_mapper, 5);
  fuse_frame(restored, 5);
  expect_same_leaves(old_mapper.tree(), restored.tree());
  auto next = restored.next_update(100.2);
  ASSERT_TRUE(next.has_value());
  EXPECT_FALSE(next->full);
  EXPECT_EQ(next->version, 19u);
  EXPECT_EQ(next->base_version, 18u);
  EXPECT_GT(next->changed_voxels, 0u);
}

TEST_F(CheckpointTest, RestoreRefusesAMapperThatAlreadyMappedAndTreesOfAnotherResolution) {
  Mapper mapper(MapperParams{});
  fuse_frame(mapper, 0);
  EXPECT_THROW(mapper.restore(make_tree(MapperParams{}), 5), std::logic_error);
  Mapper fresh(MapperParams{});
  MapperParams coarse;
  coarse.resolution = 0.2;
  EXPECT_THROW(fresh.restore(make_tree(coarse), 5), std::invalid_argument);
  EXPECT_THROW(fresh.restore(make_tree(MapperParams{}), 0), std::invalid_argument);
}

TEST_F(CheckpointTest, ATruncatedDamagedOrForeignFileIsRefusedWithTheFileNamed) {
  Mapper mapper(MapperParams{});
  for (int i = 0; i < 3; ++i) fuse_frame(mapper, i);
  write_checkpoint(file_, mapper.tree(), CheckpointInfo{});
  const std::string good = contents(file_);
  const std::size_t body = good.find("\ntree\n") + 6;
  ASSERT_LT(body, good.size());
  const std::string bad = dir_ + "/bad.checkpoint";

  put(bad, "");
  expect_refused(bad, MapperParams{}, "empty");
  put(bad, good.substr(0, 40));  // inside the header
  expect_refused(bad, MapperParams{}, "truncated");
  put(bad, good.substr(0, body + (good.size() - body) / 2));  // half the tree
  expect_refused(bad, MapperParams{}, "truncated: " + std::to_string((good.size() - body) / 2) + " of " +
                                          std::to_string(good.size() - body) + " bytes");
  put(bad, good.substr(0, good.size() - 1));  // one byte short
  expect_refused(bad, MapperParams{}, "truncated");
  put(bad, good + "x");
  expect_refused(bad, MapperParams{}, "bytes after the tree");
  std::string flipped = good;
  flipped[body + (good.size() - body) / 3] ^= 0x10;
  put(bad, flipped);
  expect_refused(bad, MapperParams{}, "checksum");
  std::string header = good;
  header.replace(header.find("next_version 1"), 14, "next_versiom 1");
  put(bad, header);
  expect_refused(bad, MapperParams{}, "damaged header");
  put(bad, "# Octomap OcTree file\nsomething else entirely\n");
  expect_refused(bad, MapperParams{}, "not a checkpoint");
  MapperParams coarse;
  coarse.resolution = 0.2;
  expect_refused(file_, coarse, "resolution");
  // A directory where the file should be.
  fs::create_directory(dir_ + "/a-directory");
  expect_refused(dir_ + "/a-directory", MapperParams{}, "not a regular file");
  // The good one still reads.
  EXPECT_TRUE(read_checkpoint(file_, MapperParams{}).has_value());
}

// Tree number k of the kill test: 20000 + 40 k occupied finest leaves, far enough
// apart that none prune (about 1 MB written).
octomap::OcTree numbered_tree(int k) {
  octomap::OcTree tree(0.1);
  const int n = 20000 + 40 * k;
  for (int i = 0; i < n; ++i)
    tree.setNodeValue(octomap::point3d(0.2f * static_cast<float>(i % 100) + 0.05f,
                                       0.2f * static_cast<float>((i / 100) % 100) + 0.05f,
                                       0.2f * static_cast<float>(i / 10000) + 0.05f),
                      tree.getClampingThresMaxLog(), true);
  return tree;
}

TEST_F(CheckpointTest, AKillDuringAWriteLeavesThePreviousOrTheNewCheckpointComplete) {
  std::vector<octomap::OcTree> trees;
  for (int k = 0; k < 4; ++k) trees.push_back(numbered_tree(k));
  std::mt19937 random(19);
  int complete = 0, absent = 0, mid_write = 0;
  const int kRuns = 30;
  for (int run = 0; run < kRuns; ++run) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      // Writes checkpoints 1, 2, 3, ... until killed; checkpoint k holds trees[k % 4].
      for (int k = 1;; ++k) {
        CheckpointInfo info;
        info.next_version = static_cast<std::uint64_t>(k);
        info.frames = static_cast<std::uint64_t>(k % 4);
        write_checkpoint(file_, trees[k % 4], info);
      }
    }
    std::this_thread::sleep_for(std::chrono::microseconds(std::uniform_int_distribution<int>(0, 40000)(random)));
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));
    mid_write += fs::exists(file_ + ".tmp");  // the kill came between a write's open and its rename
    if (!fs::exists(file_)) {  // killed before the first rename
      ++absent;
      continue;
    }
    auto checkpoint = read_checkpoint(file_, MapperParams{});  // throws on a partial file
    ASSERT_TRUE(checkpoint.has_value());
    const int k = static_cast<int>(checkpoint->info.frames);
    EXPECT_EQ(checkpoint->info.next_version % 4, static_cast<std::uint64_t>(k));
    EXPECT_EQ(checkpoint->tree->getNumLeafNodes(), trees[k].getNumLeafNodes()) << "run " << run;
    ++complete;
  }
  EXPECT_EQ(complete + absent, kRuns);
  EXPECT_GT(complete, kRuns / 2);
  EXPECT_GT(mid_write, 0);  // the kills did land inside writes
  std::printf("%d kills (%d inside a write): %d left a complete checkpoint, %d came before the first one\n", kRuns,
              mid_write, complete, absent);
}

TEST_F(CheckpointTest, AFailedWriteNamesTheFileAndLeavesThePreviousCheckpoint) {
  const octomap::OcTree small = numbered_tree(0);
  CheckpointInfo info;
  info.next_version = 7;
  write_checkpoint(file_, small, info);
  const std::string before = contents(file_);
  // A write cut short by the file size limit (as by a full disk) in a child process.
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{static_cast<rlim_t>(before.size() / 2), static_cast<rlim_t>(before.size() / 2)};
    setrlimit(RLIMIT_FSIZE, &limit);
    CheckpointInfo next;
    next.next_version = 8;
    try {
      write_checkpoint(file_, numbered_tree(3), next);
    } catch (const CheckpointError& error) {
      const std::string what = error.what();
      _exit(what.find(file_) != std::string::npos && what.find("cannot write") != std::string::npos ? 0 : 3);
    }
    _exit(4);
  }
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "3: the message, 4: no error";
  EXPECT_EQ(contents(file_), before);
  EXPECT_FALSE(fs::exists(file_ + ".tmp"));
  // A directory that does not exist.
  try {
    write_checkpoint(dir_ + "/no/such/dir/map.checkpoint", small, info);
    ADD_FAILURE() << "written into a missing directory";
  } catch (const CheckpointError& error) {
    EXPECT_NE(std::string(error.what()).find(dir_ + "/no/such/dir/map.checkpoint"), std::string::npos);
  }
}

}  // namespace
}  // namespace autotrans::mapper
