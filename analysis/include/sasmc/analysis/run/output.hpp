// Tables, JSON and CSV for the reproduction.
#pragma once

#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "sasmc/core/closed_loop.hpp"
#include "sasmc/core/names.hpp"

namespace sasmc {

using NamedRun = std::pair<std::string, RunResult<2, 2, 1>>;

void print_index_table(std::ostream& out, const std::vector<NamedRun>& runs);
// {case: {index: value}}; per-joint indices as 2-element arrays; NaN (a failed run) as null.
void write_json(const std::string& path, const std::vector<NamedRun>& runs);
// One CSV per case: t, q, q_d, e, ξ, τ (applied), τ_cmd, m̂_p; named file_stem(case) (core/names.hpp),
// two cases of one stem refused before anything is written; each file written whole or not at all.
void write_csv_dir(const std::string& dir, const std::vector<NamedRun>& runs);

}  // namespace sasmc
