#include "scan_store.h"

#include <sqlite3.h>

#include <cerrno>
#include <utility>

#include "sqlite/statement.h"

namespace comap::master {
namespace {

constexpr const char* kSchemaName = "comap-scan-store";
constexpr int kSchemaVersion = 2;  // 2: scan_poses

// arrival is an explicit INTEGER PRIMARY KEY (the rowid): it is what for_each orders by,
// and unlike an implicit rowid VACUUM may not renumber it. (robot_id, seq) is the logical
// key; the UNIQUE index makes a duplicate a no-op rather than an overwrite.
constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS comap_meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS scans(
  arrival  INTEGER PRIMARY KEY,
  robot_id TEXT    NOT NULL,
  seq      INTEGER NOT NULL,
  stamp_ns INTEGER NOT NULL,
  payload  BLOB    NOT NULL,
  UNIQUE (robot_id, seq));
CREATE TABLE IF NOT EXISTS rejections(reason TEXT PRIMARY KEY, count INTEGER NOT NULL);
)sql";

// Version 2: the optimized pose of each scan (translation, unit quaternion x y z w).
constexpr const char* kPosesSchema = R"sql(
CREATE TABLE IF NOT EXISTS scan_poses(
  robot_id TEXT NOT NULL, seq INTEGER NOT NULL,
  x REAL NOT NULL, y REAL NOT NULL, z REAL NOT NULL,
  qx REAL NOT NULL, qy REAL NOT NULL, qz REAL NOT NULL, qw REAL NOT NULL,
  PRIMARY KEY (robot_id, seq));
)sql";

using Stmt = sqlite::Statement;
using Use = sqlite::StatementUse;
using sqlite::column_text;

}  // namespace

struct ScanStore::Statements {
  Stmt insert, contains, get, for_each, size, robots, count_rejection, rejections, put_pose, poses;
};

namespace {

std::optional<StoreError::Cause> cause_of_errno(int e) {
  switch (e) {
    case ENOSPC:
    case EDQUOT:
      return StoreError::Cause::full;
    case EROFS:
    case EACCES:
    case EPERM:
      return StoreError::Cause::read_only;
    default:
      return std::nullopt;
  }
}

// The errno of the last failed system call on one of the connection's files (0: none).
int last_errno_of(sqlite3_file* file) {
  int e = 0;
  if (file && file->pMethods &&
      file->pMethods->xFileControl(file, SQLITE_FCNTL_LAST_ERRNO, &e) != SQLITE_OK)
    e = 0;
  return e;
}

}  // namespace

// SQLite reports a full disk as SQLITE_FULL and a read-only file as SQLITE_READONLY; a failed
// write or sync of the journal may instead come as an I/O error whose errno tells the same.
// sqlite3_system_errno is the errno when the statement ended, often 0 by then (a write to the
// WAL of a file system the kernel turned read-only: SQLITE_IOERR_WRITE, errno 0), so the
// last errno of the WAL (or rollback journal) file and of the database file are asked too.
StoreError::Cause ScanStore::cause_of_last_error() const {
  if (!db_) return StoreError::Cause::other;
  const int code = sqlite3_extended_errcode(db_) & 0xff;
  if (code == SQLITE_FULL) return StoreError::Cause::full;
  if (code == SQLITE_READONLY) return StoreError::Cause::read_only;
  if (code == SQLITE_IOERR || code == SQLITE_CANTOPEN) {
    if (const auto cause = cause_of_errno(sqlite3_system_errno(db_))) return *cause;
    sqlite3_file* journal = nullptr;
    if (sqlite3_file_control(db_, "main", SQLITE_FCNTL_JOURNAL_POINTER, &journal) == SQLITE_OK)
      if (const auto cause = cause_of_errno(last_errno_of(journal))) return *cause;
    sqlite3_file* db_file = nullptr;
    if (sqlite3_file_control(db_, "main", SQLITE_FCNTL_FILE_POINTER, &db_file) == SQLITE_OK)
      if (const auto cause = cause_of_errno(last_errno_of(db_file))) return *cause;
  }
  return StoreError::Cause::other;
}

void ScanStore::fail(const std::string& what) const {
  throw StoreError(
      "scan store '" + path_ + "': " + what + ": " + (db_ ? sqlite3_errmsg(db_) : "out of memory"),
      cause_of_last_error());
}

void ScanStore::exec(const char* sql, const char* what) {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string text = message ? message : sqlite3_errmsg(db_);
    sqlite3_free(message);
    throw StoreError("scan store '" + path_ + "': " + what + ": " + text, cause_of_last_error());
  }
}

ScanStore::ScanStore(const std::string& path) : ScanStore(path, true) {}

ScanStore::ScanStore(const std::string& path, bool create)
    : path_(path), st_(std::make_unique<Statements>()) {
  try {
    const int flags = SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0);
    if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) fail("cannot open");
    sqlite3_extended_result_codes(db_, 1);
    sqlite3_busy_timeout(db_, 5000);
    const bool fresh = is_fresh_store();
    set_durability();
    if (fresh) create_schema();
    check_schema_version();  // migrating an older version in place
    prepare_statements();
  } catch (...) {
    st_.reset();
    if (db_) sqlite3_close_v2(db_);
    db_ = nullptr;
    throw;
  }
}

// True for a fresh file (no table yet). The first read of the header tells a foreign file
// ("file is not a database") and a foreign SQLite database (tables, but no comap_meta) from a
// fresh or comap file: both throw StoreError.
bool ScanStore::is_fresh_store() {
  int tables = -1;
  bool has_meta = false;
  {
    sqlite3_stmt* raw = nullptr;
    if (sqlite3_prepare_v2(db_,
                           "SELECT count(*), count(CASE WHEN name = 'comap_meta' THEN 1 END) "
                           "FROM sqlite_schema WHERE type = 'table'",
                           -1, &raw, nullptr) != SQLITE_OK)
      fail("not a comap scan store (cannot read the schema)");
    Stmt s(raw);
    if (sqlite3_step(s.get()) != SQLITE_ROW)
      fail("not a comap scan store (cannot read the schema)");
    tables = sqlite3_column_int(s.get(), 0);
    has_meta = sqlite3_column_int(s.get(), 1) > 0;
  }
  if (tables > 0 && !has_meta)
    throw StoreError("scan store '" + path_ +
                     "': not a comap scan store (an SQLite database without comap_meta)");
  return tables == 0;
}

// WAL: readers never block the writer, and a commit is one append to the log.
// synchronous=FULL: in WAL mode NORMAL syncs only at checkpoints, so a power cut can roll back
// the last commits -- scans the master has already acknowledged and the slave has therefore
// deleted. FULL syncs the log at every commit; put_batch amortizes that one fsync over a whole
// batch, which is how ingest stays above 100 scans/s.
void ScanStore::set_durability() {
  exec("PRAGMA journal_mode = WAL", "set journal_mode=WAL");
  exec("PRAGMA synchronous = FULL", "set synchronous=FULL");
  exec("PRAGMA foreign_keys = ON", "set foreign_keys");
}

// IF NOT EXISTS / OR IGNORE: two processes creating the same fresh store both succeed.
// Only this transaction is undone on an error; everything committed before stays.
void ScanStore::in_transaction(const std::string& what, const std::function<void()>& body) {
  exec("BEGIN IMMEDIATE", ("begin " + what).c_str());
  try {
    body();
    exec("COMMIT", ("commit " + what).c_str());
  } catch (...) {
    if (!sqlite3_get_autocommit(db_)) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

void ScanStore::create_schema() {
  in_transaction("creating the schema", [&] {
    exec(kSchema, "create the schema");
    exec(kPosesSchema, "create the pose table");
    const std::string meta = std::string("INSERT OR IGNORE INTO comap_meta VALUES ('schema', '") +
                             kSchemaName + "'), ('version', '" + std::to_string(kSchemaVersion) +
                             "')";
    exec(meta.c_str(), "write the schema version");
  });
}

// Version 1 (no pose table) to 2.
void ScanStore::migrate_from_version_1() {
  in_transaction("migrating the store to version 2", [&] {
    exec(kPosesSchema, "create the pose table");
    exec("UPDATE comap_meta SET value = '2' WHERE key = 'version'", "write the schema version");
  });
}

void ScanStore::check_schema_version() {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db_,
                         "SELECT (SELECT value FROM comap_meta WHERE key = 'schema'), "
                         "(SELECT value FROM comap_meta WHERE key = 'version')",
                         -1, &raw, nullptr) != SQLITE_OK)
    fail("read comap_meta");
  Stmt s(raw);
  if (sqlite3_step(s.get()) != SQLITE_ROW) fail("read comap_meta");
  const std::string name = column_text(s.get(), 0);
  std::string version = column_text(s.get(), 1);
  if (name != kSchemaName)
    throw StoreError("scan store '" + path_ + "': not a comap scan store (schema '" + name + "')");
  if (version == "1") {
    migrate_from_version_1();
    version = "2";
  }
  if (version != std::to_string(kSchemaVersion))
    throw StoreError("scan store '" + path_ + "': schema version " + version +
                     ", this build reads version " + std::to_string(kSchemaVersion));
}

void ScanStore::prepare_statements() {
  auto prepare = [&](Stmt& out, const char* sql) {
    sqlite3_stmt* raw = nullptr;
    if (sqlite3_prepare_v3(db_, sql, -1, SQLITE_PREPARE_PERSISTENT, &raw, nullptr) != SQLITE_OK)
      fail(std::string("prepare '") + sql + "'");
    out.reset(raw);
  };
  prepare(st_->insert,
          "INSERT INTO scans(robot_id, seq, stamp_ns, payload) VALUES (?1, ?2, ?3, ?4) "
          "ON CONFLICT(robot_id, seq) DO NOTHING");
  prepare(st_->contains, "SELECT 1 FROM scans WHERE robot_id = ?1 AND seq = ?2");
  prepare(st_->get,
          "SELECT robot_id, seq, stamp_ns, payload FROM scans WHERE robot_id = ?1 AND seq = ?2");
  prepare(st_->for_each, "SELECT robot_id, seq, stamp_ns, payload FROM scans ORDER BY arrival");
  prepare(st_->size, "SELECT count(*) FROM scans");
  prepare(st_->robots, "SELECT DISTINCT robot_id FROM scans ORDER BY robot_id");
  prepare(st_->count_rejection,
          "INSERT INTO rejections(reason, count) VALUES (?1, ?2) "
          "ON CONFLICT(reason) DO UPDATE SET count = count + excluded.count");
  prepare(st_->rejections, "SELECT reason, count FROM rejections ORDER BY reason");
  prepare(st_->put_pose,
          "INSERT INTO scan_poses VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9) "
          "ON CONFLICT(robot_id, seq) DO UPDATE SET x = excluded.x, y = excluded.y, "
          "z = excluded.z, qx = excluded.qx, qy = excluded.qy, qz = excluded.qz, qw = excluded.qw");
  prepare(st_->poses, "SELECT * FROM scan_poses ORDER BY robot_id, seq");
}

ScanStore::~ScanStore() {
  st_.reset();  // statements before the connection
  if (db_) sqlite3_close_v2(db_);
}

ScanStore::ScanStore(ScanStore&& other) noexcept
    : path_(std::move(other.path_)),
      db_(std::exchange(other.db_, nullptr)),
      st_(std::move(other.st_)) {}

ScanStore& ScanStore::operator=(ScanStore&& other) noexcept {
  if (this != &other) {
    st_.reset();
    if (db_) sqlite3_close_v2(db_);
    path_ = std::move(other.path_);
    db_ = std::exchange(other.db_, nullptr);
    st_ = std::move(other.st_);
  }
  return *this;
}

// SQLite opens a file it may not write read-only without saying so (sqlite3_db_readonly
// tells): on a file system still read-only the new connection would refuse every write too.
void ScanStore::reopen() {
  ScanStore fresh(path_, false);
  if (sqlite3_db_readonly(fresh.db_, "main") == 1)
    throw StoreError("scan store '" + path_ + "': opened again, but read-only",
                     StoreError::Cause::read_only);
  const auto mine = extent();
  const auto theirs = fresh.extent();
  if (theirs != mine)
    throw StoreError("scan store '" + path_ + "': opened again, but it holds " +
                     std::to_string(theirs.first) + " scans up to arrival " +
                     std::to_string(theirs.second) + " where this connection holds " +
                     std::to_string(mine.first) + " up to arrival " + std::to_string(mine.second) +
                     ": not the same store");
  *this = std::move(fresh);
}

void ScanStore::reopen_reader() { *this = ScanStore(path_, false); }

std::pair<std::uint64_t, std::int64_t> ScanStore::extent() {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db_, "SELECT count(*), coalesce(max(arrival), 0) FROM scans", -1, &raw,
                         nullptr) != SQLITE_OK)
    fail("count scans and their last arrival");
  Stmt s(raw);
  if (sqlite3_step(s.get()) != SQLITE_ROW) fail("count scans and their last arrival");
  return {static_cast<std::uint64_t>(sqlite3_column_int64(s.get(), 0)),
          sqlite3_column_int64(s.get(), 1)};
}

scan::AckStatus ScanStore::insert(const StoredScan& scan) {
  Use use(st_->insert.get());
  sqlite3_stmt* s = use.stmt;
  // SQLITE_STATIC: the bytes outlive the step (they are reset at the end of this scope).
  sqlite3_bind_text(s, 1, scan.robot_id.data(), static_cast<int>(scan.robot_id.size()),
                    SQLITE_STATIC);
  sqlite3_bind_int64(s, 2, static_cast<sqlite3_int64>(scan.seq));
  sqlite3_bind_int64(s, 3, static_cast<sqlite3_int64>(scan.stamp_ns));
  // An empty payload is bound as a zero-length blob, not NULL.
  static const std::uint8_t kNothing = 0;
  sqlite3_bind_blob64(s, 4, scan.payload.empty() ? &kNothing : scan.payload.data(),
                      scan.payload.size(), SQLITE_STATIC);
  if (sqlite3_step(s) != SQLITE_DONE)
    fail("store scan (" + scan.robot_id + ", " + std::to_string(scan.seq) + ")");
  return sqlite3_changes(db_) == 1 ? scan::AckStatus::stored : scan::AckStatus::duplicate;
}

// One statement in autocommit mode is its own transaction: atomic, synced at its end.
scan::AckStatus ScanStore::put(const StoredScan& scan) { return insert(scan); }

std::vector<scan::AckStatus> ScanStore::put_batch(const std::vector<StoredScan>& scans) {
  return put_batch(scans, {});
}

std::vector<scan::AckStatus> ScanStore::put_batch(
    const std::vector<StoredScan>& scans, const std::map<std::string, int>& rejection_counts) {
  std::vector<scan::AckStatus> results;
  results.reserve(scans.size());
  if (scans.empty() && rejection_counts.empty()) return results;
  in_transaction("a batch of scans", [&] {
    for (const StoredScan& scan : scans) results.push_back(insert(scan));
    for (const auto& [reason, n] : rejection_counts) add_rejections(reason, n);
  });
  return results;
}

bool ScanStore::contains(std::string_view robot_id, std::uint32_t seq) {
  Use use(st_->contains.get());
  sqlite3_bind_text(use.stmt, 1, robot_id.data(), static_cast<int>(robot_id.size()), SQLITE_STATIC);
  sqlite3_bind_int64(use.stmt, 2, static_cast<sqlite3_int64>(seq));
  const int rc = sqlite3_step(use.stmt);
  if (rc != SQLITE_ROW && rc != SQLITE_DONE)
    fail("look up scan (" + std::string(robot_id) + ", " + std::to_string(seq) + ")");
  return rc == SQLITE_ROW;
}

namespace {

// A row of (robot_id, seq, stamp_ns, payload).
void read_scan_row(sqlite3_stmt* stmt, StoredScan& scan) {
  scan.robot_id = column_text(stmt, 0);
  scan.seq = static_cast<std::uint32_t>(sqlite3_column_int64(stmt, 1));
  scan.stamp_ns = sqlite3_column_int64(stmt, 2);
  const auto* bytes = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt, 3));
  const auto n = static_cast<std::size_t>(sqlite3_column_bytes(stmt, 3));
  scan.payload.assign(bytes, bytes + (bytes ? n : 0));
}

}  // namespace

std::optional<StoredScan> ScanStore::get(std::string_view robot_id, std::uint32_t seq) {
  Use use(st_->get.get());
  sqlite3_bind_text(use.stmt, 1, robot_id.data(), static_cast<int>(robot_id.size()), SQLITE_STATIC);
  sqlite3_bind_int64(use.stmt, 2, static_cast<sqlite3_int64>(seq));
  const int rc = sqlite3_step(use.stmt);
  if (rc == SQLITE_DONE) return std::nullopt;
  if (rc != SQLITE_ROW)
    fail("read scan (" + std::string(robot_id) + ", " + std::to_string(seq) + ")");
  StoredScan scan;
  read_scan_row(use.stmt, scan);
  return scan;
}

void ScanStore::for_each(const std::function<void(const StoredScan&)>& visit) {
  Use use(st_->for_each.get());
  StoredScan scan;
  for (;;) {
    const int rc = sqlite3_step(use.stmt);
    if (rc == SQLITE_DONE) return;
    if (rc != SQLITE_ROW) fail("read scans in arrival order");
    read_scan_row(use.stmt, scan);
    visit(scan);
  }
}

std::uint64_t ScanStore::size() {
  Use use(st_->size.get());
  if (sqlite3_step(use.stmt) != SQLITE_ROW) fail("count scans");
  return static_cast<std::uint64_t>(sqlite3_column_int64(use.stmt, 0));
}

std::vector<std::string> ScanStore::robots() {
  Use use(st_->robots.get());
  std::vector<std::string> out;
  for (;;) {
    const int rc = sqlite3_step(use.stmt);
    if (rc == SQLITE_DONE) return out;
    if (rc != SQLITE_ROW) fail("list robots");
    out.push_back(column_text(use.stmt, 0));
  }
}

// In autocommit mode its own transaction; inside put_batch part of the batch's.
void ScanStore::count_rejection(std::string_view reason, int n) { add_rejections(reason, n); }

void ScanStore::add_rejections(std::string_view reason, int n) {
  if (n <= 0) return;
  Use use(st_->count_rejection.get());
  sqlite3_bind_text(use.stmt, 1, reason.data(), static_cast<int>(reason.size()), SQLITE_STATIC);
  sqlite3_bind_int64(use.stmt, 2, n);
  if (sqlite3_step(use.stmt) != SQLITE_DONE)
    fail("count a rejection (" + std::string(reason) + ")");
}

std::map<std::string, std::uint64_t> ScanStore::rejections() {
  Use use(st_->rejections.get());
  std::map<std::string, std::uint64_t> out;
  for (;;) {
    const int rc = sqlite3_step(use.stmt);
    if (rc == SQLITE_DONE) return out;
    if (rc != SQLITE_ROW) fail("read rejection counters");
    out[column_text(use.stmt, 0)] = static_cast<std::uint64_t>(sqlite3_column_int64(use.stmt, 1));
  }
}

void ScanStore::put_poses(const std::vector<StoredPose>& poses) {
  if (poses.empty()) return;
  in_transaction("storing poses", [&] {
    for (const StoredPose& p : poses) {
      Use use(st_->put_pose.get());
      const Eigen::Quaterniond q(p.T_world_robot.rotation());
      const Eigen::Vector3d t = p.T_world_robot.translation();
      sqlite3_bind_text(use.stmt, 1, p.robot_id.data(), static_cast<int>(p.robot_id.size()),
                        SQLITE_STATIC);
      sqlite3_bind_int64(use.stmt, 2, static_cast<sqlite3_int64>(p.seq));
      const double values[7] = {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
      for (int i = 0; i < 7; ++i) sqlite3_bind_double(use.stmt, 3 + i, values[i]);
      if (sqlite3_step(use.stmt) != SQLITE_DONE)
        fail("store the pose of scan (" + p.robot_id + ", " + std::to_string(p.seq) + ")");
    }
  });
}

ScanStore::PoseMap ScanStore::pose_map() {
  PoseMap out;
  for (const StoredPose& p : poses()) out[{p.robot_id, p.seq}] = p.T_world_robot;
  return out;
}

std::vector<StoredPose> ScanStore::poses() {
  Use use(st_->poses.get());
  std::vector<StoredPose> out;
  for (;;) {
    const int rc = sqlite3_step(use.stmt);
    if (rc == SQLITE_DONE) return out;
    if (rc != SQLITE_ROW) fail("read scan poses");
    StoredPose p;
    p.robot_id = column_text(use.stmt, 0);
    p.seq = static_cast<std::uint32_t>(sqlite3_column_int64(use.stmt, 1));
    double v[7];
    for (int i = 0; i < 7; ++i) v[i] = sqlite3_column_double(use.stmt, 2 + i);
    p.T_world_robot = Eigen::Isometry3d::Identity();
    p.T_world_robot.linear() =
        Eigen::Quaterniond(v[6], v[3], v[4], v[5]).normalized().toRotationMatrix();
    p.T_world_robot.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    out.push_back(std::move(p));
  }
}

}  // namespace comap::master
