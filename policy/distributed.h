// Data-parallel training across processes and machines with LibTorch's c10d ProcessGroupGloo
// (issue 5, item 4), torch-free. Every rank runs the same Trainer on the same data folder and
// seed; each takes its shard of every batch (policy/training.h); gradient sums are all-reduced
// before every optimizer step; rank 0 writes the checkpoints.
//
// Rendezvous: rank 0 serves a c10d TCPStore at --master HOST:PORT, the other ranks connect to
// it; Gloo then connects every pair of ranks over TCP. Each rank's Gloo device binds to the
// interface named by GLOO_SOCKET_IFNAME when set, to 127.0.0.1 when the master is local
// (localhost, 127.x), and otherwise to the address this machine's hostname resolves to (c10d's
// default device).
//
// Needs the Gloo headers at build time (Debian: libgloo-dev; LibTorch links libgloo0 already).
// Without them the project still builds and DataParallel::Available() is false.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

namespace gos {

struct DataParallelOptions {
  int world_size = 1;
  int rank = 0;
  std::string master_host = "127.0.0.1";
  int master_port = 29500;
  double timeout_s = 300;  // for the rendezvous and every collective
};

// "HOST:PORT" -> host and port; throws InputError("--master: ...") on a bad value.
void ParseMasterAddress(const std::string& text, std::string* host, int* port);

class DataParallel {
 public:
  // Joins the group (blocks until all world_size ranks have joined, or throws after the
  // timeout). Throws InputError for a rank outside [0, world_size), std::runtime_error when
  // the group cannot be formed or Gloo is not available.
  explicit DataParallel(const DataParallelOptions& options);
  // A group whose rendezvous is a c10d FileStore at `store_file` (ranks on one machine or a
  // shared file system; the tests use it). Every rank names the same file, which should be
  // fresh: a file left by an earlier group confuses the rendezvous.
  DataParallel(const std::filesystem::path& store_file, int rank, int world_size,
               double timeout_s = 60);
  ~DataParallel();
  DataParallel(const DataParallel&) = delete;
  DataParallel& operator=(const DataParallel&) = delete;

  // Whether this build has ProcessGroupGloo.
  static bool Available();

  int rank() const { return rank_; }
  int world_size() const { return world_size_; }

  // data[0 .. count) <- its sum over the ranks. Every rank calls it with the same count.
  void AllReduceSum(float* data, int64_t count);
  // data[0 .. count) <- rank 0's values.
  void Broadcast(float* data, int64_t count);
  void Barrier();

 private:
  struct Group;
  std::unique_ptr<Group> group_;
  int rank_ = 0;
  int world_size_ = 1;
};

}  // namespace gos
