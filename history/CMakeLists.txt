# History database of inspections (SQLite / PostgreSQL), statistical process control and its
# charts. Above inspect/ and reports/; the app and the GUI use it.
cadinspect_add_library(NAME history
  SOURCES
    file_digest.cpp
    history_schema.cpp
    history_store.cpp
    inspection_record.cpp
    postgres_database.cpp
    spc.cpp
    spc_charts.cpp
    sql_database.cpp
    sqlite_database.cpp
  PUBLIC_DEPS cadinspect::inspect cadinspect::reports
  PRIVATE_DEPS opencv_core opencv_imgproc SQLite::SQLite3 PostgreSQL::PostgreSQL OpenSSL::Crypto)
