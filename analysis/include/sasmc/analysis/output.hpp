// Tables, JSON and CSV for the reproduction.
#pragma once

#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "sasmc/core/closed_loop.hpp"

namespace sasmc {

using NamedRun = std::pair<std::string, RunResult<2, 2, 1>>;

void print_index_table(std::ostream& out, const std::vector<NamedRun>& runs);
// {case: {index: value}}; per-joint indices as 2-element arrays; NaN (a failed run) as null.
void write_json(const std::string& path, const std::vector<NamedRun>& runs);
// One CSV per case: t, q, q_d, e, ξ, τ (applied), τ_cmd, m̂_p.
void write_csv_dir(const std::string& dir, const std::vector<NamedRun>& runs);
// "SSMC I(ii)" -> "SSMC_I_ii"
std::string file_stem(const std::string& case_name);

}  // namespace sasmc
