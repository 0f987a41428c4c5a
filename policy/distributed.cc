// DataParallel over c10d's ProcessGroupGloo (policy/distributed.h). GOS_HAVE_GLOO is defined
// by policy/CMakeLists.txt when the Gloo headers were found.
#include "policy/distributed.h"

#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "base/error.h"

#if GOS_HAVE_GLOO
#include <ATen/ATen.h>
#include <c10/util/Exception.h>
#include <torch/csrc/distributed/c10d/FileStore.hpp>
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>
#endif

namespace gos {

void ParseMasterAddress(const std::string& text, std::string* host, int* port) {
  const size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    throw InputError("--master: '" + text + "' is not HOST:PORT");
  }
  const std::string port_text = text.substr(colon + 1);
  char* end = nullptr;
  const long value = std::strtol(port_text.c_str(), &end, 10);
  if (*end != '\0' || value < 1 || value > 65535) {
    throw InputError("--master: port '" + port_text + "' is not in 1..65535");
  }
  *host = text.substr(0, colon);
  *port = static_cast<int>(value);
}

#if GOS_HAVE_GLOO

namespace {

bool IsLoopback(const std::string& host) {
  return host == "localhost" || host.rfind("127.", 0) == 0 || host == "::1";
}

c10::intrusive_ptr<c10d::ProcessGroupGloo::Options> GlooOptions(const std::string& host,
                                                                double timeout_s) {
  auto options = c10d::ProcessGroupGloo::Options::create(
      std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000)));
  if (const char* interface = std::getenv("GLOO_SOCKET_IFNAME"); interface && *interface) {
    options->devices.push_back(c10d::ProcessGroupGloo::createDeviceForInterface(interface));
  } else if (IsLoopback(host)) {
    options->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1"));
  } else {
    options->devices.push_back(c10d::ProcessGroupGloo::createDefaultDevice());
  }
  return options;
}

std::string FirstLine(const c10::Error& error) {
  std::string what = error.what_without_backtrace();
  return what.substr(0, what.find('\n'));
}

void CheckRank(int rank, int world_size) {
  if (world_size < 1) throw InputError("--world-size must be at least 1");
  if (rank < 0 || rank >= world_size) {
    throw InputError("--rank " + std::to_string(rank) + " is not in 0.." +
                     std::to_string(world_size - 1));
  }
}

}  // namespace

struct DataParallel::Group {
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> process_group;
};

bool DataParallel::Available() { return true; }

DataParallel::DataParallel(const DataParallelOptions& options)
    : rank_(options.rank), world_size_(options.world_size) {
  CheckRank(rank_, world_size_);
  group_ = std::make_unique<Group>();
  const std::string where = options.master_host + ":" + std::to_string(options.master_port);
  try {
    c10d::TCPStoreOptions store_options;
    store_options.port = static_cast<std::uint16_t>(options.master_port);
    store_options.isServer = rank_ == 0;
    store_options.numWorkers = world_size_;
    store_options.waitWorkers = true;
    store_options.timeout =
        std::chrono::milliseconds(static_cast<int64_t>(options.timeout_s * 1000));
    group_->store = c10::make_intrusive<c10d::TCPStore>(options.master_host, store_options);
    group_->process_group = c10::make_intrusive<c10d::ProcessGroupGloo>(
        group_->store, rank_, world_size_, GlooOptions(options.master_host, options.timeout_s));
  } catch (const c10::Error& error) {
    throw std::runtime_error("data-parallel group at " + where + " (rank " + std::to_string(rank_) +
                             " of " + std::to_string(world_size_) + "): " + FirstLine(error));
  } catch (const std::exception& error) {
    throw std::runtime_error("data-parallel group at " + where + " (rank " + std::to_string(rank_) +
                             " of " + std::to_string(world_size_) + "): " + error.what());
  }
}

DataParallel::DataParallel(const std::filesystem::path& store_file, int rank, int world_size,
                           double timeout_s)
    : rank_(rank), world_size_(world_size) {
  CheckRank(rank_, world_size_);
  group_ = std::make_unique<Group>();
  try {
    group_->store = c10::make_intrusive<c10d::FileStore>(store_file.string(), world_size_);
    group_->store->setTimeout(std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000)));
    group_->process_group = c10::make_intrusive<c10d::ProcessGroupGloo>(
        group_->store, rank_, world_size_, GlooOptions("127.0.0.1", timeout_s));
  } catch (const c10::Error& error) {
    throw std::runtime_error("data-parallel group over " + store_file.string() + ": " +
                             FirstLine(error));
  }
}

DataParallel::~DataParallel() = default;

void DataParallel::AllReduceSum(float* data, int64_t count) {
  if (world_size_ == 1 || count == 0) return;
  std::vector<at::Tensor> tensors = {at::from_blob(data, {count}, at::kFloat)};
  try {
    group_->process_group->allreduce(tensors)->wait();
  } catch (const c10::Error& error) {
    throw std::runtime_error("data-parallel all-reduce: " + FirstLine(error));
  }
}

void DataParallel::Broadcast(float* data, int64_t count) {
  if (world_size_ == 1 || count == 0) return;
  std::vector<at::Tensor> tensors = {at::from_blob(data, {count}, at::kFloat)};
  try {
    group_->process_group->broadcast(tensors)->wait();
  } catch (const c10::Error& error) {
    throw std::runtime_error("data-parallel broadcast: " + FirstLine(error));
  }
}

void DataParallel::Barrier() {
  if (world_size_ == 1) return;
  try {
    group_->process_group->barrier()->wait();
  } catch (const c10::Error& error) {
    throw std::runtime_error("data-parallel barrier: " + FirstLine(error));
  }
}

#else  // !GOS_HAVE_GLOO

struct DataParallel::Group {};

bool DataParallel::Available() { return false; }

namespace {
[[noreturn]] void ThrowUnavailable() {
  throw std::runtime_error(
      "data-parallel training needs ProcessGroupGloo: this gos was built without the Gloo "
      "headers (install libgloo-dev and rebuild)");
}
}  // namespace

DataParallel::DataParallel(const DataParallelOptions& options)
    : rank_(options.rank), world_size_(options.world_size) {
  ThrowUnavailable();
}
DataParallel::DataParallel(const std::filesystem::path&, int rank, int world_size, double)
    : rank_(rank), world_size_(world_size) {
  ThrowUnavailable();
}
DataParallel::~DataParallel() = default;
void DataParallel::AllReduceSum(float*, int64_t) { ThrowUnavailable(); }
void DataParallel::Broadcast(float*, int64_t) { ThrowUnavailable(); }
void DataParallel::Barrier() { ThrowUnavailable(); }

#endif  // GOS_HAVE_GLOO

}  // namespace gos
