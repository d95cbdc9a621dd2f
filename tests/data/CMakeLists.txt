# The data/ suite: real database files in per-test temporary directories. SQLiteCpp
# and SQLite are linked for the tests that inspect or tamper with a file directly.
selfassess_test(data_test
  SOURCES
    durability_test.cc
    experience_store_test.cc
    mission_end_test.cc
    open_errors_test.cc
    rebuild_test.cc
    records_test.cc
    schema_test.cc
    store_test_support.h
    write_batch_test.cc
  LIBS selfassess::data SQLiteCpp SQLite::SQLite3
)
