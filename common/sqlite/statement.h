#pragma once
// The few RAII pieces every SQLite store here uses (the master's scan store, the slave's
// outbox): a prepared statement that finalizes itself, a use of one that resets it however the
// use ends, and a text column as a std::string. Header-only: only the stores link SQLite.
#include <sqlite3.h>

#include <memory>
#include <string>

namespace comap::sqlite {

struct StatementDeleter {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using Statement = std::unique_ptr<sqlite3_stmt, StatementDeleter>;

// Resets a statement (and clears its bindings) when a use of it ends, however it ends.
class StatementUse {
 public:
  explicit StatementUse(sqlite3_stmt* s) : stmt(s) {}
  ~StatementUse() {
    sqlite3_reset(stmt);
    sqlite3_clear_bindings(stmt);
  }
  StatementUse(const StatementUse&) = delete;
  StatementUse& operator=(const StatementUse&) = delete;
  sqlite3_stmt* const stmt;
};

inline std::string column_text(sqlite3_stmt* s, int i) {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(s, i));
  return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(s, i))) : std::string();
}

}  // namespace comap::sqlite
