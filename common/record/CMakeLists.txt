# Recording into SQLite (softloop-record): the store and its schema, gap detection, CSV export (no DDS), and the
# recorder loop over introspect::Observer.
find_package(SQLite3 REQUIRED)
softloop_add_library(record
  SOURCES store.cpp gaps.cpp export.cpp recorder.cpp
  DEPS softloop::introspect SQLite::SQLite3)
