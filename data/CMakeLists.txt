# data/: persistence — the SQLite experience store, its schema and migrations.
# Depends on model/ only; SQLite, SQLiteCpp and nlohmann-json stay private.
selfassess_module(data
  SOURCES
    experience_store.h
    mission_owner_locks.cc
    mission_owner_locks.h
    records.cc
    records.h
    schema.cc
    schema.h
    sqlite_errors.cc
    sqlite_errors.h
    sqlite_experience_store.cc
    sqlite_experience_store.h
    sqlite_store_impl.h
    sqlite_store_reads.cc
    sqlite_store_rebuild.cc
    sqlite_store_writes.cc
    timestamp.cc
    timestamp.h
  PRIVATE_LIBS SQLiteCpp SQLite::SQLite3 nlohmann_json::nlohmann_json fmt::fmt
)
