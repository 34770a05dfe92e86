#pragma once
// The slave's durable outbox (SQLite; the one file this core touches, as the master's scan
// store is the master's): every scan is written here, committed and synced, BEFORE it is sent,
// and deleted only when the master answers for it (stored, already stored, or rejected:
// scan/ack_status.h). So a scan survives the slave's crash or power cut between being taken
// and being acknowledged; a slave restarted with the same file sends what is still pending
// before anything new, and the master's store, keyed by (robot, seq), never stores one twice.
//
// One file per robot: the robot id is written at creation and checked at every open. While a
// store is open the file is held in SQLite's exclusive locking mode, so a second slave on the
// same file is refused at once (its error names the file) instead of sending another robot's
// scans or deleting what the first still owes.
//
// Scans are opaque bytes here (the node stores the CDR bytes it sends). One OutboxStore is one
// connection: use it from one thread at a time.
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

struct sqlite3;

namespace comap::slave {

// What was attempted on which outbox, and SQLite's own message.
class OutboxError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct OutboxScan {
  std::uint32_t seq = 0;
  std::int64_t stamp_ns = 0;          // measurement stamp
  std::vector<std::uint8_t> payload;  // opaque: what gets sent
};

class OutboxStore {
 public:
  // Opens or creates the outbox of `robot_id` at path (WAL journal, synchronous=FULL,
  // exclusive lock). Throws OutboxError naming the path when the file cannot be opened, is
  // not a comap outbox, belongs to another robot, or is open in another slave.
  OutboxStore(const std::string& path, const std::string& robot_id);
  ~OutboxStore();
  OutboxStore(OutboxStore&&) noexcept;
  OutboxStore& operator=(OutboxStore&&) noexcept;
  OutboxStore(const OutboxStore&) = delete;
  OutboxStore& operator=(const OutboxStore&) = delete;

  // Durable when it returns true. False, and nothing changed, when `scan.seq` is already
  // pending (the pending copy is the one owed to the master).
  bool put(const OutboxScan& scan);
  // Deletes the given scans (answered by the master) in ONE transaction; seqs that are not
  // pending are ignored.
  void remove(const std::vector<std::uint32_t>& seqs);
  std::optional<OutboxScan> get(std::uint32_t seq);
  // The pending seqs in the order they were put.
  std::vector<std::uint32_t> pending();
  std::size_t size();

  const std::string& path() const { return path_; }
  const std::string& robot_id() const { return robot_id_; }

 private:
  struct Statements;
  void exec(const char* sql, const std::string& what);
  [[noreturn]] void fail(const std::string& what) const;
  void open_schema();

  std::string path_, robot_id_;
  sqlite3* db_ = nullptr;
  std::unique_ptr<Statements> st_;
};

}  // namespace comap::slave
