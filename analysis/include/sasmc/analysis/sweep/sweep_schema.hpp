// The keys of a sweep file, once: the parser checks every table's keys against this list (an
// unknown key is a located error naming the allowed ones), and `sasmc help sweep-file` prints it.
#pragma once

#include <set>
#include <string>
#include <vector>

namespace sasmc {

struct SweepFileKey {
  std::string table;    // "sweep", "parameter", "failure", "limits"; "" for the file's top-level tables
  std::string key;
  std::string type;
  std::string default_value;  // "required", or what applies when the key is absent
  std::string meaning;
};

// Every key of every table, in the order `help sweep-file` prints them.
const std::vector<SweepFileKey>& sweep_file_schema();
// The keys a table allows (the parser's check).
std::set<std::string> sweep_file_keys(const std::string& table);
// The text of `sasmc help sweep-file`: one block per table, each key with its type, default and meaning.
std::string sweep_file_help();

}  // namespace sasmc
