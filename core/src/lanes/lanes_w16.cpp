// The batch kernel at W = 16: two AVX-512 batches of 8 interleaved; CMake sets this file's ISA flags.
#define SASMC_LANE_W 16
#define SASMC_LANE_FMA 1
#define SASMC_LANE_SUFFIX w16
#include "lane_entry.hpp"
