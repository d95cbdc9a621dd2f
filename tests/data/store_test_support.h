// Helpers of the data/ tests: a per-test temporary directory, a raw sqlite3
// connection to inspect or tamper with a store's file, and short constructors of
// signatures, contexts and observations.
#ifndef SELFASSESS_TESTS_DATA_STORE_TEST_SUPPORT_H_
#define SELFASSESS_TESTS_DATA_STORE_TEST_SUPPORT_H_

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <stdlib.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "data/sqlite_experience_store.h"
#include "model/context.h"
#include "model/error.h"
#include "model/performance_model.h"
#include "model/signature.h"

// Fails the test (and returns) unless the Result holds a value; prints the error.
#define ASSERT_OK(expression)                                                      \
  do {                                                                             \
    const auto& assert_ok_result = (expression);                                   \
    ASSERT_TRUE(assert_ok_result.has_value()) << assert_ok_result.error().message; \
  } while (false)

#define EXPECT_OK(expression)                                                      \
  do {                                                                             \
    const auto& expect_ok_result = (expression);                                   \
    EXPECT_TRUE(expect_ok_result.has_value()) << expect_ok_result.error().message; \
  } while (false)

namespace selfassess::testing_support {

// A fresh directory under the system temporary directory, removed with everything
// in it when the object dies.
class TempDir {
 public:
  TempDir() {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "selfassess-data-test-XXXXXX").string();
    const char* made = ::mkdtemp(pattern.data());
    if (made == nullptr) ADD_FAILURE() << "mkdtemp failed for " << pattern;
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code error;
    std::filesystem::permissions(path_, std::filesystem::perms::owner_all,
                                 std::filesystem::perm_options::add, error);
    std::filesystem::remove_all(path_, error);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // path()/name as a string.
  std::string File(std::string_view name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// A raw sqlite3 connection, independent of the store (a "second program").
class RawDb {
 public:
  explicit RawDb(const std::string& path) {
    if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) {
      ADD_FAILURE() << "sqlite3_open " << path << ": " << sqlite3_errmsg(db_);
    }
  }
  ~RawDb() { sqlite3_close(db_); }
  RawDb(const RawDb&) = delete;
  RawDb& operator=(const RawDb&) = delete;

  // Runs SQL; returns the SQLite result code (SQLITE_OK on success).
  int Exec(const std::string& sql) {
    char* message = nullptr;
    const int code = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message);
    if (message != nullptr) {
      last_error_ = message;
      sqlite3_free(message);
    }
    return code;
  }
  // The first column of the first row of a query, as an integer; nullopt when the
  // query fails or returns no row.
  std::optional<int64_t> QueryInt(const std::string& sql) {
    sqlite3_stmt* statement = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &statement, nullptr) != SQLITE_OK) {
      last_error_ = sqlite3_errmsg(db_);
      return std::nullopt;
    }
    std::optional<int64_t> value;
    if (sqlite3_step(statement) == SQLITE_ROW) value = sqlite3_column_int64(statement, 0);
    sqlite3_finalize(statement);
    return value;
  }
  // Every row's first column as text.
  std::vector<std::string> QueryStrings(const std::string& sql) {
    std::vector<std::string> values;
    sqlite3_stmt* statement = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &statement, nullptr) != SQLITE_OK) {
      last_error_ = sqlite3_errmsg(db_);
      return values;
    }
    while (sqlite3_step(statement) == SQLITE_ROW) {
      const unsigned char* text = sqlite3_column_text(statement, 0);
      values.emplace_back(text == nullptr ? "" : reinterpret_cast<const char*>(text));
    }
    sqlite3_finalize(statement);
    return values;
  }
  const std::string& last_error() const { return last_error_; }

 private:
  sqlite3* db_ = nullptr;
  std::string last_error_;
};

inline Signature Sig(std::string_view text) {
  auto signature = Signature::Parse(text);
  if (!signature) ADD_FAILURE() << signature.error().message;
  return signature ? *signature : Signature(Term::Constant("invalid"));
}

inline Context Ctx(std::vector<std::string> features = {}) {
  auto context = Context::Parse(features);
  if (!context) ADD_FAILURE() << context.error().message;
  return context ? *context : Context();
}

inline Observation Obs(std::string_view signature, Outcome outcome,
                       std::optional<double> duration_s = std::nullopt,
                       std::vector<std::string> context = {}) {
  return Observation{Sig(signature), Ctx(std::move(context)), outcome, duration_s};
}

// Opens a store or fails the test with the error.
inline std::unique_ptr<SqliteExperienceStore> OpenOrDie(const std::string& path,
                                                        SqliteStoreOptions options = {}) {
  auto store = SqliteExperienceStore::Open(path, options);
  if (!store) {
    ADD_FAILURE() << "Open(" << path << "): " << store.error().message;
    return nullptr;
  }
  return std::move(*store);
}

// Number of rows of `table`, counted through a separate connection.
inline std::optional<int64_t> CountRows(const std::string& path,
                                        const std::string& table) {
  RawDb raw(path);
  return raw.QueryInt("SELECT count(*) FROM " + table);
}

}  // namespace selfassess::testing_support

#endif  // SELFASSESS_TESTS_DATA_STORE_TEST_SUPPORT_H_
