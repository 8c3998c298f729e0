// A column map as a small TOML file, so that logs with other column names load unedited:
//   [columns]             # logical name = the log's header
//   q1 = "pos_meas1"
//   q_dot1 = "vel_meas1"
//   tau1 = "tau_con1"
//   ignored = ["pos_filt1", "tau_fric1"]   # the log's other columns, known but not used
// Logical names: q, q_dot, tau, u, tau_meas, q_d, xi, beta_hat_E, z followed by an index ≥ 1, and
// dt_ctrl. Strict: a syntax error, an unknown table or logical name, a non-string value, two
// logical names from one header are each an InputError naming the file, the line and the key.
#pragma once

#include <string>
#include <vector>

#include "sasmc/hw_replay/log_csv.hpp"

namespace sasmc {

ColumnMap load_column_map(const std::string& path);

// The text of a column map that reads a log whose headers are the logical names themselves (what
// `sasmc convert` writes): `name = "name"` for each of columns, after `comment` as # lines.
std::string identity_column_map(const std::vector<std::string>& columns, const std::string& comment);

}  // namespace sasmc
