#include "outbox_store.h"

#include <sqlite3.h>

#include <utility>

#include "sqlite/statement.h"

namespace comap::slave {
// Named, not anonymous: the unity build batches this file with others, and Statements (a
// member of a class with external linkage) holds these types.
namespace outbox_sql {

constexpr const char* kSchemaName = "comap-slave-outbox";
constexpr const char* kSchemaVersion = "1";

// queued is an explicit INTEGER PRIMARY KEY: the order scans were put in, which pending()
// returns (a restarted slave sends the oldest first). seq is the master's key with the robot
// id, so it is unique here.
constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS comap_meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS outbox(
  queued   INTEGER PRIMARY KEY,
  seq      INTEGER NOT NULL UNIQUE,
  stamp_ns INTEGER NOT NULL,
  payload  BLOB    NOT NULL);
)sql";

using Stmt = sqlite::Statement;
using Use = sqlite::StatementUse;
using sqlite::column_text;

}  // namespace outbox_sql

using namespace outbox_sql;

struct OutboxStore::Statements {
  Stmt put, remove, get, pending, size;
};

void OutboxStore::fail(const std::string& what) const {
  throw OutboxError("outbox '" + path_ + "': " + what + ": " +
                    (db_ ? sqlite3_errmsg(db_) : "out of memory"));
}

void OutboxStore::exec(const char* sql, const std::string& what) {
  char* message = nullptr;
  const int rc = sqlite3_exec(db_, sql, nullptr, nullptr, &message);
  if (rc == SQLITE_OK) return;
  std::string text = message ? message : sqlite3_errmsg(db_);
  sqlite3_free(message);
  if ((rc & 0xff) == SQLITE_BUSY) text += " (is another slave using this outbox?)";
  throw OutboxError("outbox '" + path_ + "': " + what + ": " + text);
}

OutboxStore::OutboxStore(const std::string& path, const std::string& robot_id)
    : path_(path), robot_id_(robot_id), st_(std::make_unique<Statements>()) {
  try {
    if (robot_id.empty()) throw OutboxError("outbox '" + path + "': no robot id");
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
        SQLITE_OK)
      fail("cannot open");
    sqlite3_extended_result_codes(db_, 1);
    // Short: a lock held this long is another live slave, not a restart (a killed process's
    // locks go with it).
    sqlite3_busy_timeout(db_, 500);
    // Exclusive before WAL: the WAL index then lives in this process's memory (no -shm file)
    // and the lock taken by the first write below is held until the store is closed.
    exec("PRAGMA locking_mode = EXCLUSIVE", "set locking_mode=EXCLUSIVE");
    exec("PRAGMA journal_mode = WAL", "set journal_mode=WAL");
    // FULL: WAL with NORMAL syncs only at checkpoints, and a power cut could then lose a scan
    // the source has already let go of.
    exec("PRAGMA synchronous = FULL", "set synchronous=FULL");
    open_schema();
  } catch (...) {
    st_.reset();
    if (db_) sqlite3_close_v2(db_);
    db_ = nullptr;
    throw;
  }
}

// Creates the schema in a fresh file or checks an existing one, in one exclusive transaction
// (which also takes the lock that keeps other slaves out).
void OutboxStore::open_schema() {
  exec("BEGIN EXCLUSIVE", "lock the outbox");
  try {
    int tables = 0;
    bool has_meta = false;
    {
      sqlite3_stmt* raw = nullptr;
      if (sqlite3_prepare_v2(db_,
                             "SELECT count(*), count(CASE WHEN name = 'comap_meta' THEN 1 END) "
                             "FROM sqlite_schema WHERE type = 'table'",
                             -1, &raw, nullptr) != SQLITE_OK)
        fail("not a comap outbox (cannot read the schema)");
      Stmt s(raw);
      if (sqlite3_step(s.get()) != SQLITE_ROW) fail("not a comap outbox (cannot read the schema)");
      tables = sqlite3_column_int(s.get(), 0);
      has_meta = sqlite3_column_int(s.get(), 1) > 0;
    }
    if (tables > 0 && !has_meta)
      throw OutboxError("outbox '" + path_ +
                        "': not a comap outbox (an SQLite database without comap_meta)");
    if (tables == 0) {
      exec(kSchema, "create the schema");
      sqlite3_stmt* raw = nullptr;
      if (sqlite3_prepare_v2(db_,
                             "INSERT INTO comap_meta VALUES ('schema', ?1), ('version', ?2), "
                             "('robot_id', ?3)",
                             -1, &raw, nullptr) != SQLITE_OK)
        fail("write the schema version");
      Stmt s(raw);
      sqlite3_bind_text(s.get(), 1, kSchemaName, -1, SQLITE_STATIC);
      sqlite3_bind_text(s.get(), 2, kSchemaVersion, -1, SQLITE_STATIC);
      sqlite3_bind_text(s.get(), 3, robot_id_.data(), static_cast<int>(robot_id_.size()),
                        SQLITE_STATIC);
      if (sqlite3_step(s.get()) != SQLITE_DONE) fail("write the schema version");
    } else {
      sqlite3_stmt* raw = nullptr;
      if (sqlite3_prepare_v2(db_,
                             "SELECT (SELECT value FROM comap_meta WHERE key = 'schema'), "
                             "(SELECT value FROM comap_meta WHERE key = 'version'), "
                             "(SELECT value FROM comap_meta WHERE key = 'robot_id')",
                             -1, &raw, nullptr) != SQLITE_OK)
        fail("read comap_meta");
      Stmt s(raw);
      if (sqlite3_step(s.get()) != SQLITE_ROW) fail("read comap_meta");
      const std::string name = column_text(s.get(), 0), version = column_text(s.get(), 1),
                        owner = column_text(s.get(), 2);
      if (name != kSchemaName)
        throw OutboxError("outbox '" + path_ + "': not a comap outbox (schema '" + name + "')");
      if (version != kSchemaVersion)
        throw OutboxError("outbox '" + path_ + "': version " + version +
                          ", this build reads version " + kSchemaVersion);
      if (owner != robot_id_)
        throw OutboxError("outbox '" + path_ + "' belongs to robot '" + owner + "', not '" +
                          robot_id_ + "'");
    }
    exec("COMMIT", "create or check the schema");
  } catch (...) {
    if (!sqlite3_get_autocommit(db_)) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  auto prepare = [&](Stmt& out, const char* sql) {
    sqlite3_stmt* raw = nullptr;
    if (sqlite3_prepare_v3(db_, sql, -1, SQLITE_PREPARE_PERSISTENT, &raw, nullptr) != SQLITE_OK)
      fail(std::string("prepare '") + sql + "'");
    out.reset(raw);
  };
  prepare(st_->put,
          "INSERT INTO outbox(seq, stamp_ns, payload) VALUES (?1, ?2, ?3) "
          "ON CONFLICT(seq) DO NOTHING");
  prepare(st_->remove, "DELETE FROM outbox WHERE seq = ?1");
  prepare(st_->get, "SELECT seq, stamp_ns, payload FROM outbox WHERE seq = ?1");
  prepare(st_->pending, "SELECT seq FROM outbox ORDER BY queued");
  prepare(st_->size, "SELECT count(*) FROM outbox");
}

OutboxStore::~OutboxStore() {
  st_.reset();  // statements before the connection
  if (db_) sqlite3_close_v2(db_);
}

OutboxStore::OutboxStore(OutboxStore&& other) noexcept
    : path_(std::move(other.path_)),
      robot_id_(std::move(other.robot_id_)),
      db_(std::exchange(other.db_, nullptr)),
      st_(std::move(other.st_)) {}

OutboxStore& OutboxStore::operator=(OutboxStore&& other) noexcept {
  if (this != &other) {
    st_.reset();
    if (db_) sqlite3_close_v2(db_);
    path_ = std::move(other.path_);
    robot_id_ = std::move(other.robot_id_);
    db_ = std::exchange(other.db_, nullptr);
    st_ = std::move(other.st_);
  }
  return *this;
}

// One statement in autocommit mode is its own transaction: atomic, synced at its end.
bool OutboxStore::put(const OutboxScan& scan) {
  Use use(st_->put.get());
  sqlite3_bind_int64(use.stmt, 1, static_cast<sqlite3_int64>(scan.seq));
  sqlite3_bind_int64(use.stmt, 2, static_cast<sqlite3_int64>(scan.stamp_ns));
  static const std::uint8_t kNothing = 0;  // an empty payload is a zero-length blob, not NULL
  sqlite3_bind_blob64(use.stmt, 3, scan.payload.empty() ? &kNothing : scan.payload.data(),
                      scan.payload.size(), SQLITE_STATIC);
  if (sqlite3_step(use.stmt) != SQLITE_DONE) fail("store scan " + std::to_string(scan.seq));
  return sqlite3_changes(db_) == 1;
}

void OutboxStore::remove(const std::vector<std::uint32_t>& seqs) {
  if (seqs.empty()) return;
  exec("BEGIN IMMEDIATE", "begin removing acknowledged scans");
  try {
    for (const std::uint32_t seq : seqs) {
      Use use(st_->remove.get());
      sqlite3_bind_int64(use.stmt, 1, static_cast<sqlite3_int64>(seq));
      if (sqlite3_step(use.stmt) != SQLITE_DONE) fail("remove scan " + std::to_string(seq));
    }
    exec("COMMIT", "commit removing acknowledged scans");
  } catch (...) {
    if (!sqlite3_get_autocommit(db_)) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::optional<OutboxScan> OutboxStore::get(std::uint32_t seq) {
  Use use(st_->get.get());
  sqlite3_bind_int64(use.stmt, 1, static_cast<sqlite3_int64>(seq));
  const int rc = sqlite3_step(use.stmt);
  if (rc == SQLITE_DONE) return std::nullopt;
  if (rc != SQLITE_ROW) fail("read scan " + std::to_string(seq));
  OutboxScan scan;
  scan.seq = static_cast<std::uint32_t>(sqlite3_column_int64(use.stmt, 0));
  scan.stamp_ns = sqlite3_column_int64(use.stmt, 1);
  const auto* bytes = static_cast<const std::uint8_t*>(sqlite3_column_blob(use.stmt, 2));
  const auto n = static_cast<std::size_t>(sqlite3_column_bytes(use.stmt, 2));
  scan.payload.assign(bytes, bytes + (bytes ? n : 0));
  return scan;
}

std::vector<std::uint32_t> OutboxStore::pending() {
  Use use(st_->pending.get());
  std::vector<std::uint32_t> out;
  for (;;) {
    const int rc = sqlite3_step(use.stmt);
    if (rc == SQLITE_DONE) return out;
    if (rc != SQLITE_ROW) fail("list pending scans");
    out.push_back(static_cast<std::uint32_t>(sqlite3_column_int64(use.stmt, 0)));
  }
}

std::size_t OutboxStore::size() {
  Use use(st_->size.get());
  if (sqlite3_step(use.stmt) != SQLITE_ROW) fail("count pending scans");
  return static_cast<std::size_t>(sqlite3_column_int64(use.stmt, 0));
}

}  // namespace comap::slave
