// The batch kernel at W = 1 on a CPU with FMA (SLEEF's purecfma functions).
#define SASMC_LANE_W 1
#define SASMC_LANE_FMA 1
#define SASMC_LANE_SUFFIX w1
#include "lane_entry.hpp"
