// The 6-4 SASMC II case through the installed headers and libraries: the set-up
// of paper_sim() (sasmc::scenarios), one run as `sasmc reproduce` runs it (the lanes at W = 1,
// sasmc::core), and its indices printed with 17 significant digits, one "name value" per line, for
// tests/consumer/run.sh to compare with the installed `sasmc reproduce paper-sim --json`. It also
// names a check of the catalogue (sasmc::checks) and reads a scenario file (its argument).
#include <cstdio>
#include <span>
#include <string>

#include "sasmc/core/lanes.hpp"
#include "sasmc/proofs_checks/checks.hpp"
#include "sasmc/scenarios/paper_sim.hpp"
#include "sasmc/scenarios/scenario.hpp"

int main(int argc, char** argv) {
  using namespace sasmc;
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer SCENARIO.toml\n");
    return 2;
  }
  try {
    const Scenario sc = load_scenario(argv[1]);
    const RunSetup setup = paper_sim();
    const RunCase* c = nullptr;
    for (const auto& rc : setup.cases)
      if (rc.name == "SASMC II") c = &rc;
    if (!c) return 3;
    const lanes::Job job{&setup.plant, &c->controller, setup.q0, setup.q0_dot};
    lanes::validate(job, setup.options);
    const auto run = lanes::run(1, setup.trajectory, setup.options, std::span(&job, 1))[0];
    std::printf("# sasmc %s; scenario %s with %zu controllers; %zu checks in the catalogue\n", SASMC_PACKAGE_VERSION,
                sc.name.c_str(), sc.controllers.size(), checks::check_catalogue().size());
    std::printf("status %s\n", to_string(run.status));
    const auto& x = run.indices;
    std::printf("L2_e %.17g\n", x.L2_e);
    for (int i = 0; i < 2; ++i) {
      std::printf("eM[%d] %.17g\neF[%d] %.17g\nLef[%d] %.17g\n", i + 1, x.eM[i], i + 1, x.eF[i], i + 1, x.Lef[i]);
      std::printf("Lu[%d] %.17g\nLdu[%d] %.17g\n", i + 1, x.Lu[i], i + 1, x.Ldu[i]);
    }
    std::printf("mp_hat_final %.17g\nxi_max %.17g\n", x.beta_hat_E_final[0], x.xi_max);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
