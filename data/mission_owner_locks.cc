#include "data/mission_owner_locks.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <memory>

namespace selfassess::internal {
namespace {

struct flock ByteOf(int64_t id, short type) {
  struct flock lock;
  std::memset(&lock, 0, sizeof lock);
  lock.l_type = type;
  lock.l_whence = SEEK_SET;
  lock.l_start = static_cast<off_t>(id);
  lock.l_len = 1;
  lock.l_pid = 0;  // required to be 0 for open-file-description locks
  return lock;
}

// The filesystem (or kernel) does not do open-file-description locks.
bool Unsupported(int error) {
  return error == EINVAL || error == ENOLCK || error == ENOSYS;
}

}  // namespace

Result<std::unique_ptr<MissionOwnerLocks>> MissionOwnerLocks::Open(
    const std::string& database_path) {
  std::string path = database_path + "-lock";
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    return MakeError(
        ErrorCode::kIo,
        fmt::format("cannot open the mission lock file '{}' of database '{}': {}", path,
                    database_path, std::strerror(errno)));
  }
  return std::unique_ptr<MissionOwnerLocks>(new MissionOwnerLocks(fd, std::move(path)));
}

MissionOwnerLocks::~MissionOwnerLocks() {
  if (fd_ >= 0) ::close(fd_);
}

Result<void> MissionOwnerLocks::Hold(int64_t id) {
  std::lock_guard lock(mutex_);
  if (fd_ < 0 || held_.contains(id)) return Ok();
  struct flock byte = ByteOf(id, F_WRLCK);
  if (::fcntl(fd_, F_OFD_SETLK, &byte) != 0) {
    const int error = errno;
    if (Unsupported(error)) return Ok();
    return MakeError(
        ErrorCode::kIo,
        fmt::format("cannot lock mission {} in '{}': {}", id, path_,
                    error == EAGAIN || error == EACCES
                        ? "another running program holds it (was the database replaced?)"
                        : std::strerror(error)));
  }
  held_.insert(id);
  return Ok();
}

void MissionOwnerLocks::Release(int64_t id) {
  std::lock_guard lock(mutex_);
  if (fd_ < 0 || held_.erase(id) == 0) return;
  struct flock byte = ByteOf(id, F_UNLCK);
  (void)::fcntl(fd_, F_OFD_SETLK, &byte);
}

MissionOwnerLocks::Owner MissionOwnerLocks::Probe(int64_t id) const {
  std::lock_guard lock(mutex_);
  if (held_.contains(id)) return Owner::kThisStore;
  if (fd_ < 0) return Owner::kUnknown;
  // F_OFD_GETLK reports a lock that would conflict with ours; our own description's
  // locks never conflict, which is why held_ is asked first.
  struct flock byte = ByteOf(id, F_WRLCK);
  if (::fcntl(fd_, F_OFD_GETLK, &byte) != 0) return Owner::kUnknown;
  return byte.l_type == F_UNLCK ? Owner::kGone : Owner::kAlive;
}

}  // namespace selfassess::internal
