// The mutation build's switch (core/include/sasmc/core/mutation.hpp): SASMC_MUTANT read once, before
// main. Compiled only with -DSASMC_MUTATION=ON.
#include "sasmc/core/mutation.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace sasmc::mutation {
namespace {

Id from_environment() {
  const char* v = std::getenv("SASMC_MUTANT");
  Id id = Id::none;
  if (v != nullptr && *v != '\0' && std::strcmp(v, "none") != 0) {
    bool found = false;
    for (std::size_t i = 0; i < std::size(infos); ++i)
      if (std::strcmp(v, infos[i].name) == 0) {
        id = static_cast<Id>(static_cast<int>(i) + 1);
        found = true;
      }
    if (!found) {
      std::string names;
      for (const auto& m : infos) names += std::string(names.empty() ? "" : ", ") + m.name;
      std::fprintf(stderr, "error: SASMC_MUTANT = \"%s\": expected none or one of %s\n", v, names.c_str());
      std::exit(2);
    }
  }
  const char* what = id == Id::none ? "none" : infos[static_cast<int>(id) - 1].what;
  std::fprintf(stderr, "sasmc MUTATION BUILD (seeded faults, not for use): active mutant %s%s%s%s\n",
               id == Id::none ? "none" : infos[static_cast<int>(id) - 1].name, id == Id::none ? "" : " (",
               id == Id::none ? "" : what, id == Id::none ? "" : ")");
  return id;
}

}  // namespace

const Id active = from_environment();

bool generic_active() noexcept {
  return active != Id::none && std::strcmp(infos[static_cast<int>(active) - 1].part, "lanes") != 0;
}

const char* active_name() noexcept { return active == Id::none ? "none" : infos[static_cast<int>(active) - 1].name; }

}  // namespace sasmc::mutation
