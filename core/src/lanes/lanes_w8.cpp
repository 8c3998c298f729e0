// The batch kernel at W = 8 (AVX-512F); CMake sets this file's ISA flags.
#define SASMC_LANE_W 8
#define SASMC_LANE_FMA 1
#define SASMC_LANE_SUFFIX w8
#include "lane_entry.hpp"
