// Internal to data/: how a store tells a mission whose program is still running from
// one whose program died, through one advisory lock per running mission on a side file
// beside the database (PATH-lock).
//
// Why a lock and not a stored process id: a lock is released by the kernel when its
// holder dies, however it dies (kill -9, a crash, the OOM killer), and it cannot be
// mistaken for a live one after a process id is reused, after a reboot, or from
// another PID namespace (a container sharing the file), which a stored pid, boot id and
// start time each get wrong in one of those cases. SQLite's WAL mode already requires
// every connection to be on the same host (its -shm file is shared memory), so a
// host-local lock sees every writer there can be.
//
// The locks are Linux open-file-description locks (fcntl F_OFD_SETLK) on byte `id` of
// the side file: unlike classic POSIX record locks they belong to this store's own
// file description, so two stores in one process see each other's locks, and closing
// some other descriptor of the file (as SQLite or a test may) releases nothing. A
// filesystem without them (some network or FUSE filesystems) makes every probe
// kUnknown, and then no mission is ever closed as interrupted: the safe side.
//
// The side file is created with the store's database and must not be deleted while a
// program has the database open (like PATH-wal and PATH-shm): a new file would hold
// none of the running missions' locks.
#ifndef SELFASSESS_DATA_MISSION_OWNER_LOCKS_H_
#define SELFASSESS_DATA_MISSION_OWNER_LOCKS_H_

#include <cstdint>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <utility>

#include "model/error.h"

namespace selfassess::internal {

class MissionOwnerLocks {
 public:
  // Whether a mission's program still runs, as far as its lock tells.
  enum class Owner {
    kThisStore,  // this object holds its lock
    kAlive,      // another store (this process or another) holds its lock
    kGone,       // nobody holds it: its program ended without closing the mission
    kUnknown,    // the lock could not be probed (no side file, unsupported filesystem)
  };

  // Locks for the database at `database_path`, on `database_path + "-lock"`, created
  // (mode 0644) when missing. Errors (kIo) naming the side file when it cannot be
  // opened or created.
  [[nodiscard]] static Result<std::unique_ptr<MissionOwnerLocks>> Open(
      const std::string& database_path);
  // No side file: every probe is kUnknown and Hold does nothing (in-memory databases).
  MissionOwnerLocks() = default;
  ~MissionOwnerLocks();  // closes the file: releases every lock this object holds
  MissionOwnerLocks(const MissionOwnerLocks&) = delete;
  MissionOwnerLocks& operator=(const MissionOwnerLocks&) = delete;

  // Takes the lock of mission `id` for this object. Errors (kIo) when another store
  // holds it (a live mission with this id: the database was replaced under a running
  // program) or the filesystem refuses the lock for another reason than not supporting
  // it; an unsupported filesystem is not an error (the mission is then never found
  // gone). Thread-safe.
  [[nodiscard]] Result<void> Hold(int64_t id);
  // Releases the lock of mission `id` if this object holds it. Thread-safe.
  void Release(int64_t id);
  // Who holds the lock of mission `id`. Thread-safe; writes nothing.
  Owner Probe(int64_t id) const;

 private:
  explicit MissionOwnerLocks(int fd, std::string path)
      : fd_(fd), path_(std::move(path)) {}

  int fd_ = -1;
  std::string path_;
  mutable std::mutex mutex_;  // guards held_
  std::set<int64_t> held_;
};

}  // namespace selfassess::internal

#endif  // SELFASSESS_DATA_MISSION_OWNER_LOCKS_H_
