// The batch kernel at W = 4 (AVX2); CMake sets this file's ISA flags.
#define SASMC_LANE_W 4
#define SASMC_LANE_FMA 1
#define SASMC_LANE_SUFFIX w4
#include "lane_entry.hpp"
