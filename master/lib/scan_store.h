#pragma once
// The master's durable scan store (SQLite). A scan is stored here, committed and synced,
// before the master acknowledges it; a restarted master replays it in arrival order to
// re-fuse the same map, with the optimized poses stored beside the scans. Duplicates (same robot_id
// + seq) are recognised and never overwrite what is stored. Rejection counters live in the same
// file.
//
// One ScanStore is one connection: use it from one thread at a time.
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "scan/ack_status.h"

struct sqlite3;
struct sqlite3_stmt;

namespace comap::master {

// What was attempted on which store, and SQLite's own message. `cause` tells a full disk (or
// quota) and a read-only file or file system from other failures: both may pass (space is
// freed, the file system is mounted read-write again), so the master holds what it could not
// store and tries again. A full disk passes on the same connection; a file system the kernel
// turned read-only under an open connection (a disk error, ext4's errors=remount-ro) does not:
// that connection's files stay on the failed mount even once the disk is mounted again, and
// only a new connection (ScanStore::reopen) reaches it.
class StoreError : public std::runtime_error {
 public:
  enum class Cause { other, full, read_only };
  explicit StoreError(const std::string& what, Cause cause = Cause::other)
      : std::runtime_error(what), cause_(cause) {}
  Cause cause() const { return cause_; }

 private:
  Cause cause_;
};

constexpr std::string_view store_error_cause_name(StoreError::Cause cause) {
  switch (cause) {
    case StoreError::Cause::full:
      return "full";
    case StoreError::Cause::read_only:
      return "read-only";
    case StoreError::Cause::other:
      break;
  }
  return "failing";
}

// The pose the master's pose graph gave a stored scan (its robot pose in the world).
struct StoredPose {
  std::string robot_id;
  std::uint32_t seq = 0;
  Eigen::Isometry3d T_world_robot = Eigen::Isometry3d::Identity();
};

struct StoredScan {
  std::string robot_id;
  std::uint32_t seq = 0;
  std::int64_t stamp_ns = 0;          // measurement stamp
  std::vector<std::uint8_t> payload;  // opaque (the scan's CDR bytes)
};

class ScanStore {
 public:
  // Opens or creates the store at path (WAL journal, synchronous=FULL). Throws StoreError
  // naming the path when the file cannot be opened or is not a comap scan store.
  explicit ScanStore(const std::string& path);
  ~ScanStore();
  ScanStore(ScanStore&&) noexcept;
  ScanStore& operator=(ScanStore&&) noexcept;
  ScanStore(const ScanStore&) = delete;
  ScanStore& operator=(const ScanStore&) = delete;

  // Every write either completes or leaves the store as it was and throws StoreError (its
  // cause says whether the disk was full or the file read-only); the store stays usable.

  // Stores one scan in its own transaction; durable when this returns stored (duplicate:
  // already stored, left as it was).
  scan::AckStatus put(const StoredScan& scan);
  // Stores every scan in ONE transaction (one sync for the lot: group commit); results are
  // per item, in order (a repeat inside the batch is a duplicate). On an error nothing of
  // the batch is stored and StoreError is thrown.
  std::vector<scan::AckStatus> put_batch(const std::vector<StoredScan>& scans);
  // The same, counting the batch's rejected scans (reason -> number) in the SAME transaction:
  // either the scans are stored and the rejections counted, or neither, so a retried batch
  // neither finds its scans stored unfused nor counts its rejections twice.
  std::vector<scan::AckStatus> put_batch(const std::vector<StoredScan>& scans,
                                         const std::map<std::string, int>& rejection_counts);

  bool contains(std::string_view robot_id, std::uint32_t seq);
  // One stored scan, or nullopt when it is not stored.
  std::optional<StoredScan> get(std::string_view robot_id, std::uint32_t seq);
  // Every stored scan in arrival order. The callback may throw; the store stays usable.
  void for_each(const std::function<void(const StoredScan&)>& visit);
  std::uint64_t size();
  // Distinct robot ids with at least one stored scan, sorted.
  std::vector<std::string> robots();

  // Persistent counters of rejected scans by reason (validator names, "duplicate", ...).
  void count_rejection(std::string_view reason, int n = 1);
  std::map<std::string, std::uint64_t> rejections();

  // The optimized poses: put_poses replaces those of the given scans in ONE transaction (a
  // restarted master answers the same map); poses() returns them all, by robot and seq.
  void put_poses(const std::vector<StoredPose>& poses);
  std::vector<StoredPose> poses();
  // The same, T_world_robot by (robot id, seq).
  using PoseMap = std::map<std::pair<std::string, std::uint32_t>, Eigen::Isometry3d>;
  PoseMap pose_map();

  // Opens the store's path again as a new connection and puts it in place of this one when it
  // is the same store: writable, and its scans end where this connection's do (their number
  // and the last arrival). Throws StoreError, this connection left as it was, when the path
  // cannot be opened (it is never created here), opens read-only, or holds other scans.
  void reopen();
  // The same for a connection that only reads, after the writer's reopen() succeeded: the
  // path is the same store then, and the writer may have stored more since, so the extents
  // are not compared (this connection may not even be able to read its own any more).
  void reopen_reader();

  const std::string& path() const { return path_; }

 private:
  struct Statements;
  ScanStore(const std::string& path, bool create);
  // (number of scans, last arrival): what reopen() compares.
  std::pair<std::uint64_t, std::int64_t> extent();
  // The steps of opening (the constructor, in this order).
  bool is_fresh_store();
  void set_durability();
  void create_schema();
  void check_schema_version();
  void migrate_from_version_1();
  // Runs body between BEGIN IMMEDIATE and COMMIT; on any error rolls back and rethrows.
  void in_transaction(const std::string& what, const std::function<void()>& body);
  void prepare_statements();
  void exec(const char* sql, const char* what);
  [[noreturn]] void fail(const std::string& what) const;
  StoreError::Cause cause_of_last_error() const;
  scan::AckStatus insert(const StoredScan& scan);
  void add_rejections(std::string_view reason, int n);

  std::string path_;
  sqlite3* db_ = nullptr;
  std::unique_ptr<Statements> st_;
};

}  // namespace comap::master
